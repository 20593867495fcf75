#pragma once

#include "core/capture/FrameSource.h"

#include <expected>
#include <memory>
#include <string>

namespace stereoavoid {

// How file and camera sources behave, from the command line or the GUI.
struct SourceOptions {
    bool loop = false;
    double framesPerSecond = -1.0; // < 0: the source's own pace (recorded, video, camera); 0: as fast as asked
    bool swapLeftRight = false;    // left and right the other way round (any source)
    std::string calibrationFolder; // dc1394: where the factory calibration is saved
    // Set when the source opens, for the sources with camera controls (dc1394, v4l2); a source
    // without any is refused when these are not empty (--exposure, --gain, --shutter, --white-balance).
    CameraSettings camera;
};

struct SourceError {
    enum class Kind { BadSpec, Unavailable };
    Kind kind = Kind::Unavailable;
    std::string message;
};

// A source from its SPEC (SPEC section 5): sample, dc1394[:GUID], v4l2:N, video:FILE,
// dir:PATH, replay:DIR. A malformed spec is a BadSpec; a source that cannot be had (no camera,
// a missing folder) is Unavailable. The source is returned open, with options.camera set; camera
// settings a source cannot take (no controls, a feature it lacks, a value out of its range) are
// a BadSpec naming the option, and the source is closed again.
std::expected<std::unique_ptr<FrameSource>, SourceError> openSource(const std::string &spec, const SourceOptions &options);
// The BadSpec check of openSource alone, opening nothing: for a command line to be refused
// before a window opens.
std::expected<void, SourceError> checkSourceSpec(const std::string &spec);

// Whether a source of this spec can take camera settings, opening nothing: only dc1394 and v4l2
// cameras have controls. The BadSpec names the option of the first feature given:
// "--exposure: sample has no camera controls (only dc1394 and v4l2 cameras have)".
std::expected<void, SourceError> checkCameraSettings(const std::string &spec, const CameraSettings &camera);
// The same refusal for a source that is not a spec: `what` is "--left/--right (a pair of files)".
SourceError noCameraControls(const std::string &what, const CameraSettings &camera);

// A source for one pair of image files (--left / --right).
std::unique_ptr<FrameSource> pairSource(const std::string &left, const std::string &right, const SourceOptions &options);
// The same, opened, as openSource returns a source: a file that cannot be read is Unavailable.
std::expected<std::unique_ptr<FrameSource>, SourceError> openPairSource(const std::string &left, const std::string &right,
                                                                        const SourceOptions &options);

} // namespace stereoavoid
