#pragma once

#include "core/capture/CameraControls.h"
#include "core/capture/RobotDrive.h"
#include "core/decision/GroundParameters.h"

#include <opencv2/core.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <expected>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace stereoavoid {

// What a simulated source knows exactly about a frame, beyond its pixels.
struct FrameTruth {
    cv::Mat1f disparity; // of the left view, in pixels at the frame's size; 0 = at infinity (sky)
    double x = 0.0;      // the robot's pose when the frame was taken: world frame, metres
    double y = 0.0;
    double headingDeg = 0.0;
    int collisions = 0; // until this frame
};

// One stereo pair as a source delivers it, before rectification.
struct CapturedPair {
    cv::Mat left;  // 8-bit grey or BGR
    cv::Mat right;
    long long sequence = 0;      // stamped by FrameSource::grab, from 0, increasing
    // Capture time in microseconds since the Unix epoch (system clock): the device's own stamp
    // where it has one, else the moment grab() received the frame.
    std::int64_t timestampUs = 0;
    std::string origin;           // where it came from: file names, a camera GUID
    std::shared_ptr<const FrameTruth> truth; // a simulated source's; null for the others
};

// What a source is doing, for whoever shows it to the operator.
enum class SourceState { Closed, Searching, Streaming, Reconnecting, Failed };

struct SourceStatus {
    SourceState state = SourceState::Closed;
    std::string message; // why, for Failed and Reconnecting
};

std::string_view toString(SourceState state);

struct GrabError {
    enum class Kind { Timeout, EndOfStream, Failed };
    Kind kind = Kind::Failed;
    std::string message;
};

// A source of stereo pairs: a camera, files, a video, a recording. Errors come back as values.
// grab() is not virtual: it stamps sequence numbers and the capture time, then asks the
// source's own hook for the pixels.
class FrameSource
{
public:
    using StatusListener = std::function<void(const SourceStatus &)>;

    virtual ~FrameSource() = default;

    std::expected<void, std::string> open();
    std::expected<CapturedPair, GrabError> grab(std::chrono::milliseconds timeout);
    // May be called from another thread while grab() waits: the wait ends promptly.
    void close();

    virtual std::string description() const = 0;
    // A live device (a camera) runs at its own pace and cannot wait; files and recordings can.
    virtual bool isLive() const { return false; }
    // A calibration that comes with the frames (the bundled sample, a recording), if any.
    virtual std::string calibrationFile() const { return {}; }
    // Exposure, gain, shutter, white balance, for a camera that has them; none for files.
    virtual CameraControls *cameraControls() { return nullptr; }
    // Frames the device delivered that no grab returned (a newer one had come), since construction.
    virtual long long framesSkipped() const { return 0; }
    // Where the camera sits above the floor, when the source knows it exactly (a simulated course):
    // the ground step's mount where the operator gave none.
    virtual std::optional<CameraMount> cameraMount() const { return std::nullopt; }
    // A simulated robot that the suggestions move (closed loop); none for real sources.
    virtual RobotDrive *robotDrive() { return nullptr; }

    void setStatusListener(StatusListener listener);
    SourceStatus status() const;
    bool isOpen() const { return m_open.load(); }

protected:
    virtual std::expected<void, std::string> openDevice() = 0;
    // Fills left, right, origin and, where the device has a clock, timestampUs.
    virtual std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) = 0;
    // Must make a grabFrame() that is waiting in another thread return.
    virtual void closeDevice() = 0;

    void reportStatus(SourceState state, std::string message = {});

private:
    std::atomic<bool> m_open{false};
    long long m_nextSequence = 0;
    mutable std::mutex m_statusMutex;
    SourceStatus m_status;
    StatusListener m_listener;
};

} // namespace stereoavoid
