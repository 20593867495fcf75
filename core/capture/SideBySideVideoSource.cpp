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
    // A new device each time: a reader of an earlier opening may still hold the old one.
    const auto fresh = std::make_shared<Device>();
    m_device.store(fresh);
    const std::lock_guard lock(fresh->mutex);
    cv::VideoCapture &capture = fresh->capture;
    reportStatus(SourceState::Searching);
    bool opened = false;
    try {
        if (m_path.empty()) {
            opened = capture.open(m_index, cv::CAP_V4L2);
        } else {
            std::error_code ec;
            if (!std::filesystem::exists(m_path, ec))
                return std::unexpected(m_path + ": no such file");
            opened = capture.open(m_path);
        }
    } catch (const cv::Exception &e) {
        return std::unexpected(m_description + ": " + e.msg);
    }
    if (!opened)
        return std::unexpected(m_path.empty()
                                   ? m_description + ": no V4L2 camera at /dev/video" + std::to_string(m_index)
                                   : m_path + ": not a video OpenCV can read");
    const double fps = m_path.empty() ? 0.0 : capture.get(cv::CAP_PROP_FPS);
    m_clock.setPeriod(m_options.realTime && fps > 0.0 ? std::chrono::microseconds(static_cast<long long>(1e6 / fps))
                                                      : std::chrono::microseconds(0));
    m_clock.restart();
    m_frameNumber = 0;
    if (m_path.empty()) {
        const std::shared_ptr<Device> device = fresh;
        const std::string description = m_description;
        m_skippedBefore = m_skipped.load();
        m_reader.store(std::make_shared<NewestFrameReader>(
            [device, description]() -> std::expected<cv::Mat, std::string> {
                const std::lock_guard deviceLock(device->mutex);
                cv::Mat frame;
                try {
                    if (device->capture.read(frame) && !frame.empty())
                        return frame;
                } catch (const cv::Exception &e) {
                    return std::unexpected(description + ": " + e.msg);
                }
                return std::unexpected(description + ": no frame from the camera");
            },
            [device] {
                const std::lock_guard deviceLock(device->mutex);
                device->capture.release();
            }));
    }
    reportStatus(SourceState::Streaming);
    return {};
}

std::expected<CapturedPair, GrabError> SideBySideVideoSource::grabFrame(std::chrono::milliseconds timeout)
{
    return m_path.empty() ? grabFromCamera(timeout) : grabFromFile();
}

std::expected<CapturedPair, GrabError> SideBySideVideoSource::grabFromCamera(std::chrono::milliseconds timeout)
{
    const std::shared_ptr<NewestFrameReader> reader = m_reader.load();
    if (!reader)
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    NewestFrameReader::Result result = reader->waitForNewest(timeout);
    m_skipped = m_skippedBefore + reader->framesSkipped();
    switch (result.kind) {
    case NewestFrameReader::Result::Kind::Frame: break;
    case NewestFrameReader::Result::Kind::Timeout:
        return std::unexpected(GrabError{GrabError::Kind::Timeout, m_description + ": no frame yet"});
    case NewestFrameReader::Result::Kind::Stopped:
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    case NewestFrameReader::Result::Kind::Failed:
        return std::unexpected(GrabError{GrabError::Kind::Failed, result.error});
    }
    auto pair = split(result.frame);
    if (pair)
        pair->timestampUs = result.readAtUs; // when it was read: its wait here is latency too
    return pair;
}

std::expected<CapturedPair, GrabError> SideBySideVideoSource::grabFromFile()
{
    if (!m_clock.waitForNextFrame())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    const std::shared_ptr<Device> device = m_device.load();
    const std::lock_guard lock(device->mutex);
    cv::VideoCapture &capture = device->capture;
    if (!capture.isOpened())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});
    bool read = capture.read(m_frame);
    if (!read && m_options.loop && m_frameNumber > 0) {
        capture.set(cv::CAP_PROP_POS_FRAMES, 0);
        read = capture.read(m_frame);
    }
    if (!read || m_frame.empty())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": end of the video"});
    return split(m_frame);
}

std::expected<CapturedPair, GrabError> SideBySideVideoSource::split(const cv::Mat &frame)
{
    if (frame.cols < 2 || frame.cols % 2 != 0)
        return std::unexpected(GrabError{GrabError::Kind::Failed,
                                         m_description + ": a side-by-side frame needs an even width, this one is "
                                             + std::to_string(frame.cols) + " px"});
    const int half = frame.cols / 2;
    CapturedPair pair;
    pair.left = frame.colRange(0, half).clone();
    pair.right = frame.colRange(half, frame.cols).clone();
    pair.origin = m_description + "#" + std::to_string(m_frameNumber++);
    return pair;
}

long long SideBySideVideoSource::framesSkipped() const
{
    return m_skipped.load();
}

std::vector<CameraFeatureState> SideBySideVideoSource::cameraFeatures()
{
    const std::shared_ptr<Device> device = m_device.load();
    std::unique_lock lock(device->mutex, std::chrono::milliseconds(kDeviceBusyMs));
    if (!lock.owns_lock()) {
        std::vector<CameraFeatureState> states;
        for (const CameraFeature feature : kCameraFeatures) {
            CameraFeatureState state;
            state.feature = feature;
            state.unavailableReason = busyMessage();
            states.push_back(std::move(state));
        }
        return states;
    }
    return readFeatures(device->capture);
}

std::string SideBySideVideoSource::busyMessage() const
{
    return m_description + " is busy: a read has waited for the camera over " + std::to_string(kDeviceBusyMs) + " ms";
}

std::vector<CameraFeatureState> SideBySideVideoSource::readFeatures(cv::VideoCapture &capture)
{
    std::vector<CameraFeatureState> states;
    const bool open = capture.isOpened();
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
            state.current.automatic = state.hasAuto && capture.get(cv::CAP_PROP_AUTO_EXPOSURE) != kExposureManual;
            state.current.value = time ? capture.get(cv::CAP_PROP_EXPOSURE) : 0.0;
            break;
        }
        case CameraFeature::Gain: {
            const auto gain = queryControl(device.fd(), V4L2_CID_GAIN);
            state.hasManual = gain.has_value();
            take(gain);
            state.current.automatic = false;
            state.current.value = gain ? capture.get(cv::CAP_PROP_GAIN) : 0.0;
            break;
        }
        case CameraFeature::Shutter:
            state.unavailableReason = "a V4L2 camera's shutter is its exposure time: set exposure";
            break;
        case CameraFeature::WhiteBalance:
            state.hasAuto = queryControl(device.fd(), V4L2_CID_AUTO_WHITE_BALANCE).has_value();
            state.current.automatic = state.hasAuto && capture.get(cv::CAP_PROP_AUTO_WB) != 0.0;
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
    const std::shared_ptr<Device> device = m_device.load();
    std::unique_lock lock(device->mutex, std::chrono::milliseconds(kDeviceBusyMs));
    if (!lock.owns_lock())
        return std::unexpected(busyMessage());
    cv::VideoCapture &capture = device->capture;
    const std::vector<CameraFeatureState> states = readFeatures(capture);
    const CameraFeatureState &state = states.at(static_cast<std::size_t>(feature));
    if (auto allowed = checkCameraFeatureValue(state, value); !allowed)
        return std::unexpected(m_description + ": " + allowed.error());
    bool set = true;
    switch (feature) {
    case CameraFeature::Exposure:
        set = capture.set(cv::CAP_PROP_AUTO_EXPOSURE, value.automatic ? kExposureAuto : kExposureManual)
            && (value.automatic || capture.set(cv::CAP_PROP_EXPOSURE, value.value));
        break;
    case CameraFeature::Gain: set = capture.set(cv::CAP_PROP_GAIN, value.value); break;
    case CameraFeature::WhiteBalance: set = capture.set(cv::CAP_PROP_AUTO_WB, 1.0); break;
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
    if (const std::shared_ptr<NewestFrameReader> reader = m_reader.exchange(nullptr)) {
        // The reader releases the camera when its read returns; closing does not wait for it.
        reader->stop();
        return;
    }
    const std::shared_ptr<Device> device = m_device.load();
    const std::lock_guard lock(device->mutex);
    device->capture.release();
}

} // namespace stereoavoid
