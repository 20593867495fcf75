#include "core/capture/SideBySideVideoSource.h"

#include <filesystem>
#include <system_error>

namespace stereoavoid {

std::unique_ptr<SideBySideVideoSource> SideBySideVideoSource::videoFile(std::string path, Options options)
{
    std::unique_ptr<SideBySideVideoSource> source(new SideBySideVideoSource);
    source->m_description = "video:" + path;
    source->m_path = std::move(path);
    source->m_options = options;
    return source;
}

std::unique_ptr<SideBySideVideoSource> SideBySideVideoSource::v4l2Camera(int index)
{
    std::unique_ptr<SideBySideVideoSource> source(new SideBySideVideoSource);
    source->m_description = "v4l2:" + std::to_string(index);
    source->m_index = index;
    source->m_options.realTime = false; // a camera paces itself
    return source;
}

std::expected<void, std::string> SideBySideVideoSource::openDevice()
{
    const std::lock_guard lock(m_mutex);
    reportStatus(SourceState::Searching);
    bool opened = false;
    try {
        if (m_path.empty()) {
            opened = m_capture.open(m_index, cv::CAP_V4L2);
        } else {
            std::error_code ec;
            if (!std::filesystem::exists(m_path, ec))
                return std::unexpected(m_path + ": no such file");
            opened = m_capture.open(m_path);
        }
    } catch (const cv::Exception &e) {
        return std::unexpected(m_description + ": " + e.msg);
    }
    if (!opened)
        return std::unexpected(m_path.empty()
                                   ? m_description + ": no V4L2 camera at /dev/video" + std::to_string(m_index)
                                   : m_path + ": not a video OpenCV can read");
    const double fps = m_path.empty() ? 0.0 : m_capture.get(cv::CAP_PROP_FPS);
    m_clock.setPeriod(m_options.realTime && fps > 0.0 ? std::chrono::microseconds(static_cast<long long>(1e6 / fps))
                                                      : std::chrono::microseconds(0));
    m_clock.restart();
    m_frameNumber = 0;
    reportStatus(SourceState::Streaming);
    return {};
}

std::expected<CapturedPair, GrabError> SideBySideVideoSource::grabFrame(std::chrono::milliseconds)
{
    if (!m_clock.waitForNextFrame())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    const std::lock_guard lock(m_mutex);
    if (!m_capture.isOpened())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    bool read = m_capture.read(m_frame);
    if (!read && !m_path.empty() && m_options.loop && m_frameNumber > 0) {
        m_capture.set(cv::CAP_PROP_POS_FRAMES, 0);
        read = m_capture.read(m_frame);
    }
    if (!read || m_frame.empty()) {
        if (m_path.empty())
            return std::unexpected(GrabError{GrabError::Kind::Failed, m_description + ": no frame from the camera"});
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": end of the video"});
    }
    if (m_frame.cols < 2 || m_frame.cols % 2 != 0)
        return std::unexpected(GrabError{GrabError::Kind::Failed,
                                         m_description + ": a side-by-side frame needs an even width, this one is "
                                             + std::to_string(m_frame.cols) + " px"});
    const int half = m_frame.cols / 2;
    CapturedPair pair;
    pair.left = m_frame.colRange(0, half).clone();
    pair.right = m_frame.colRange(half, m_frame.cols).clone();
    pair.origin = m_description + "#" + std::to_string(m_frameNumber++);
    return pair;
}

void SideBySideVideoSource::closeDevice()
{
    m_clock.cancel();
    const std::lock_guard lock(m_mutex);
    m_capture.release();
}

} // namespace stereoavoid
