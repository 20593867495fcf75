#include "core/capture/SideBySideVideoSource.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <system_error>

namespace stereoavoid {

namespace {

// V4L2's exposure modes as OpenCV passes them through CAP_PROP_AUTO_EXPOSURE.
constexpr double kExposureManual = V4L2_EXPOSURE_MANUAL;
constexpr double kExposureAuto = V4L2_EXPOSURE_APERTURE_PRIORITY;

struct ControlRange {
    double minimum = 0.0;
    double maximum = 0.0;
};

// The range of one V4L2 control, or none when the device lacks it or has it disabled.
std::optional<ControlRange> queryControl(int fd, std::uint32_t id)
{
    if (fd < 0)
        return std::nullopt;
    v4l2_queryctrl query{};
    query.id = id;
    if (::ioctl(fd, VIDIOC_QUERYCTRL, &query) != 0 || (query.flags & V4L2_CTRL_FLAG_DISABLED) != 0)
        return std::nullopt;
    return ControlRange{static_cast<double>(query.minimum), static_cast<double>(query.maximum)};
}

class DeviceFile
{
public:
    explicit DeviceFile(const std::string &path) : m_fd(::open(path.c_str(), O_RDWR | O_NONBLOCK)) {}
    ~DeviceFile()
    {
        if (m_fd >= 0)
            ::close(m_fd);
    }
    DeviceFile(const DeviceFile &) = delete;
    DeviceFile &operator=(const DeviceFile &) = delete;
    int fd() const { return m_fd; }

private:
    int m_fd = -1;
};

} // namespace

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

std::vector<CameraFeatureState> SideBySideVideoSource::cameraFeatures()
{
    const std::lock_guard lock(m_mutex);
    return readFeatures();
}

std::vector<CameraFeatureState> SideBySideVideoSource::readFeatures()
{
    std::vector<CameraFeatureState> states;
    const bool open = m_capture.isOpened();
    const DeviceFile device(open ? "/dev/video" + std::to_string(m_index) : std::string());
    for (const CameraFeature feature : kCameraFeatures) {
        CameraFeatureState state;
        state.feature = feature;
        const auto take = [&](std::optional<ControlRange> range) {
            if (range) {
                state.minimum = range->minimum;
                state.maximum = range->maximum;
            }
        };
        switch (feature) {
        case CameraFeature::Exposure: {
            const auto time = queryControl(device.fd(), V4L2_CID_EXPOSURE_ABSOLUTE);
            state.hasAuto = queryControl(device.fd(), V4L2_CID_EXPOSURE_AUTO).has_value();
            state.hasManual = time.has_value();
            take(time);
            // V4L2 counts whole steps of 100 us: raw units, like a register's.
            state.current.automatic = state.hasAuto && m_capture.get(cv::CAP_PROP_AUTO_EXPOSURE) != kExposureManual;
            state.current.value = time ? m_capture.get(cv::CAP_PROP_EXPOSURE) : 0.0;
            break;
        }
        case CameraFeature::Gain: {
            const auto gain = queryControl(device.fd(), V4L2_CID_GAIN);
            state.hasManual = gain.has_value();
            take(gain);
            state.current.automatic = false;
            state.current.value = gain ? m_capture.get(cv::CAP_PROP_GAIN) : 0.0;
            break;
        }
        case CameraFeature::Shutter:
            state.unavailableReason = "a V4L2 camera's shutter is its exposure time: set exposure";
            break;
        case CameraFeature::WhiteBalance:
            state.hasAuto = queryControl(device.fd(), V4L2_CID_AUTO_WHITE_BALANCE).has_value();
            state.current.automatic = state.hasAuto && m_capture.get(cv::CAP_PROP_AUTO_WB) != 0.0;
            break;
        }
        state.available = open && (state.hasAuto || state.hasManual);
        if (!open)
            state.unavailableReason = m_description + " is not open";
        else if (!state.available && state.unavailableReason.empty())
            state.unavailableReason = m_description + " has no " + std::string(toString(feature)) + " control";
        states.push_back(std::move(state));
    }
    return states;
}

std::expected<void, std::string> SideBySideVideoSource::setCameraFeature(CameraFeature feature,
                                                                        const CameraFeatureValue &value)
{
    const std::lock_guard lock(m_mutex);
    const std::vector<CameraFeatureState> states = readFeatures();
    const CameraFeatureState &state = states.at(static_cast<std::size_t>(feature));
    if (auto allowed = checkCameraFeatureValue(state, value); !allowed)
        return std::unexpected(m_description + ": " + allowed.error());
    bool set = true;
    switch (feature) {
    case CameraFeature::Exposure:
        set = m_capture.set(cv::CAP_PROP_AUTO_EXPOSURE, value.automatic ? kExposureAuto : kExposureManual)
            && (value.automatic || m_capture.set(cv::CAP_PROP_EXPOSURE, value.value));
        break;
    case CameraFeature::Gain: set = m_capture.set(cv::CAP_PROP_GAIN, value.value); break;
    case CameraFeature::WhiteBalance: set = m_capture.set(cv::CAP_PROP_AUTO_WB, 1.0); break;
    case CameraFeature::Shutter: set = false; break; // refused by checkCameraFeatureValue
    }
    if (!set)
        return std::unexpected(m_description + ": the camera refused " + std::string(toString(feature)) + " "
                               + formatCameraFeatureValue(feature, value));
    return {};
}

void SideBySideVideoSource::closeDevice()
{
    m_clock.cancel();
    const std::lock_guard lock(m_mutex);
    m_capture.release();
}

} // namespace stereoavoid
