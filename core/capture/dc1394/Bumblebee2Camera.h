#pragma once

#include "core/capture/CameraControls.h"
#include "core/capture/FrameSource.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stereoavoid {

class Dc1394Bus;

enum class Bumblebee2Coding {
    Colour, // Format7 RAW16: two Bayer mosaics, demosaiced to BGR
    Mono,   // Format7 MONO16: two grey images
};

struct Bumblebee2Options {
    std::optional<std::uint64_t> guid; // none: the only Bumblebee2 on the bus
    bool swapLeftRight = false;        // on top of the order the camera reports (register 0x1048)
    Bumblebee2Coding coding = Bumblebee2Coding::Colour;
    double frameRate = 0.0; // frames per second; 0: as fast as ISO 400 carries the full frame
    std::shared_ptr<Dc1394Bus> bus; // none: the real bus (LibDc1394Bus)
    // Where the factory .cal text is saved; empty: the user's cache folder (calibration/ in
    // QStandardPaths' CacheLocation, or stereo-avoid-calibration in the temporary folder).
    std::string calibrationFolder;

    // Reconnection: after this many timeouts or errors in a row the camera is closed and
    // opened again, waiting initialBackoff, doubled each failed attempt up to maxBackoff.
    int maxConsecutiveFailures = 3;
    std::chrono::milliseconds initialBackoff{500};
    std::chrono::milliseconds maxBackoff{8000};
    int maxReconnectAttempts = 0; // 0: keep trying
    std::uint32_t dmaBuffers = 4;

    // Exposure, gain, shutter, white balance: applied on open (a refusal fails the open) and
    // again after every reconnection, together with what setCameraFeature() changed since.
    CameraSettings camera;
};

// The Point Grey Bumblebee2 over IEEE-1394 (libdc1394 v2): Format7 mode 3, 16-bit interleaved
// stereo at ISO 400, POLL dequeue so that close() always ends a wait, each grab drained to the
// newest frame in the DMA ring, the factory calibration read from the camera's memory, its
// features as camera controls, and reconnection after an unplug.
class Bumblebee2Camera final : public FrameSource, public CameraControls
{
public:
    explicit Bumblebee2Camera(Bumblebee2Options options = {});
    ~Bumblebee2Camera() override;
    Bumblebee2Camera(const Bumblebee2Camera &) = delete;
    Bumblebee2Camera &operator=(const Bumblebee2Camera &) = delete;

    // "00b09d0100a1b2c3", "0x00b09d0100a1b2c3": the GUID part of `dc1394:GUID`.
    static std::optional<std::uint64_t> parseGuid(std::string_view text);
    static std::string formatGuid(std::uint64_t guid);

    std::string description() const override;
    bool isLive() const override { return true; }

    // The Triclops .cal text stored in the camera, read on the first successful open; empty
    // when the camera holds none or it could not be read.
    std::string factoryCalibration() const;
    // Where that text was saved, empty when the camera holds none or saving failed: the camera's
    // own calibration comes with its frames, so that they are rectified with it unless the user
    // names another.
    std::string calibrationFile() const override;
    // The opened camera's GUID, 0 before the first open.
    std::uint64_t guid() const;

    // Frames the camera delivered that no grab returned, because a newer one had arrived by the
    // time of the grab (corrupt ones passed over included); counted since construction. Any thread.
    long long framesSkipped() const override;

    CameraControls *cameraControls() override { return this; }
    // Unavailable, with the reason, while the camera is not streaming.
    std::vector<CameraFeatureState> cameraFeatures() override;
    std::expected<void, std::string> setCameraFeature(CameraFeature feature, const CameraFeatureValue &value) override;

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    class Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace stereoavoid
