#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/PacedClock.h"

#include <opencv2/videoio.hpp>

#include <mutex>

namespace stereoavoid {

// Side-by-side stereo from OpenCV's VideoCapture: a video file (video:FILE) or a USB stereo
// camera through V4L2 (v4l2:N). Each frame is split in half: the left half is the left image.
class SideBySideVideoSource : public FrameSource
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

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    SideBySideVideoSource() = default;

    std::string m_description;
    std::string m_path; // empty for a camera
    int m_index = -1;
    Options m_options;
    std::mutex m_mutex; // VideoCapture is not thread-safe: grab and release never overlap
    cv::VideoCapture m_capture;
    cv::Mat m_frame;
    PacedClock m_clock;
    long long m_frameNumber = 0;
};

} // namespace stereoavoid
