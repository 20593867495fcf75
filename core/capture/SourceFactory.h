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
};

struct SourceError {
    enum class Kind { BadSpec, Unavailable };
    Kind kind = Kind::Unavailable;
    std::string message;
};

// A source from its SPEC (SPEC section 5): sample, dc1394[:GUID], v4l2:N, video:FILE,
// dir:PATH, replay:DIR. A malformed spec is a BadSpec; a source that cannot be had (no camera,
// a missing folder) is Unavailable. The source is returned open.
std::expected<std::unique_ptr<FrameSource>, SourceError> openSource(const std::string &spec, const SourceOptions &options);
// The BadSpec check of openSource alone, opening nothing: for a command line to be refused
// before a window opens.
std::expected<void, SourceError> checkSourceSpec(const std::string &spec);

// A source for one pair of image files (--left / --right).
std::unique_ptr<FrameSource> pairSource(const std::string &left, const std::string &right, const SourceOptions &options);

} // namespace stereoavoid
