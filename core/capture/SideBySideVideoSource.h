#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/NewestFrameReader.h"
#include "core/capture/PacedClock.h"

#include <opencv2/videoio.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace stereoavoid {

// Side-by-side stereo from OpenCV's VideoCapture: a video file (video:FILE) or a USB stereo
// camera through V4L2 (v4l2:N). Each frame is split in half: the left half is the left image.
//
// A camera has controls where the device exposes them through OpenCV's properties: exposure
// (CAP_PROP_AUTO_EXPOSURE, CAP_PROP_EXPOSURE: V4L2's exposure time in 100 us), gain
// (CAP_PROP_GAIN, manual only: OpenCV has no property for V4L2's automatic gain) and automatic
// white balance (CAP_PROP_AUTO_WB; OpenCV offers V4L2 a temperature, not U,V). No shutter: a
// V4L2 camera's shutter is its exposure time. OpenCV reports no ranges, so they are read from
// the device (VIDIOC_QUERYCTRL). A video file has no controls.
//
// A camera is read on a thread of its own (NewestFrameReader): grab() takes the newest frame and
// counts the older ones as skipped, and closing never waits for OpenCV's blocking read. Camera
// controls wait at most kDeviceBusyMs for a read under way, then report the camera busy.
class SideBySideVideoSource : public FrameSource, private CameraControls
{
public:
    struct Options {
        bool loop = false;
        bool realTime = true; // play a file at its own frame rate
    };

    static std::unique_ptr<SideBySideVideoSource> videoFile(std::string path, Options options);
    static std::unique_ptr<SideBySideVideoSource> v4l2Camera(int index);

    std::string description() const override { return m_description; }
    bool isLive() const override { return m_path.empty(); }
    CameraControls *cameraControls() override { return m_path.empty() ? this : nullptr; }
    long long framesSkipped() const override;

    static constexpr int kDeviceBusyMs = 500;

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    SideBySideVideoSource() = default;

    std::vector<CameraFeatureState> cameraFeatures() override;
    std::expected<void, std::string> setCameraFeature(CameraFeature feature, const CameraFeatureValue &value) override;
    std::expected<CapturedPair, GrabError> grabFromFile();
    std::expected<CapturedPair, GrabError> grabFromCamera(std::chrono::milliseconds timeout);
    std::expected<CapturedPair, GrabError> split(const cv::Mat &frame);
    std::vector<CameraFeatureState> readFeatures(cv::VideoCapture &capture); // the device's mutex held
    std::string busyMessage() const;

    // VideoCapture is not thread-safe: reads, controls and release take the mutex. Shared with
    // a camera's reader thread, which may outlive the source by one read.
    struct Device {
        std::timed_mutex mutex;
        cv::VideoCapture capture;
    };

    std::string m_description;
    std::string m_path; // empty for a camera
    int m_index = -1;
    Options m_options;
    std::atomic<std::shared_ptr<Device>> m_device{std::make_shared<Device>()};
    // A camera's, while open. Shared, because close() may come while grab() waits on it.
    std::atomic<std::shared_ptr<NewestFrameReader>> m_reader;
    long long m_skippedBefore = 0; // by readers of earlier openings
    std::atomic<long long> m_skipped{0};
    cv::Mat m_frame;
    PacedClock m_clock;
    long long m_frameNumber = 0;
};

} // namespace stereoavoid
