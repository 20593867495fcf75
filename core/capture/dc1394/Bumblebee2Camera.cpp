#include "core/capture/dc1394/Bumblebee2Camera.h"

#include "core/capture/dc1394/Bumblebee2FactoryCalibration.h"
#include "core/capture/dc1394/Bumblebee2Registers.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"
#include "core/capture/dc1394/Dc1394Log.h"
#include "core/capture/dc1394/LibDc1394Bus.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <vector>

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

namespace stereoavoid {

Q_LOGGING_CATEGORY(lcDc1394, "stereoavoid.capture.dc1394", QtInfoMsg)

namespace {

using Clock = std::chrono::steady_clock;

std::string noCameraMessage()
{
    return "dc1394: no camera found on the IEEE-1394 bus (is the Bumblebee2 plugged in and powered, and /dev/fw* readable?)";
}

bool containsIgnoringCase(std::string_view text, std::string_view word)
{
    return std::search(text.begin(), text.end(), word.begin(), word.end(), [](char a, char b) {
               return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
           }) != text.end();
}

bool isBumblebee2(const Dc1394CameraId &id)
{
    return containsIgnoringCase(id.model, "Bumblebee2") || containsIgnoringCase(id.model, "BB2");
}

std::string describeCamera(const Dc1394CameraId &id)
{
    std::string text = Bumblebee2Camera::formatGuid(id.guid) + " (";
    text += id.vendor.empty() ? std::string() : id.vendor + " ";
    text += id.model.empty() ? std::string("unknown model") : id.model;
    return text + ")";
}

std::string describeCameras(const std::vector<Dc1394CameraId> &cameras)
{
    std::string text;
    for (const Dc1394CameraId &id : cameras) {
        if (!text.empty())
            text += ", ";
        text += describeCamera(id);
    }
    return text;
}

} // namespace

class Bumblebee2Camera::Impl
{
public:
    using Statuses = std::vector<SourceStatus>;

    explicit Impl(Bumblebee2Options options)
        : m_options(std::move(options))
        , m_bus(m_options.bus ? m_options.bus : std::make_shared<LibDc1394Bus>())
        , m_wakeFd(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK))
        , m_backoff(m_options.initialBackoff)
    {
    }

    ~Impl()
    {
        close();
        if (m_wakeFd >= 0)
            ::close(m_wakeFd);
    }

    std::expected<void, std::string> open()
    {
        if (m_wakeFd < 0)
            return std::unexpected(std::string("dc1394: could not create the wake-up eventfd: ") + std::strerror(errno));
        std::unique_lock lock(m_mutex);
        m_stop = false;
        std::uint64_t pending = 0;
        while (::read(m_wakeFd, &pending, sizeof pending) > 0) {
            // An earlier close() left the eventfd readable; empty it so that poll() waits again.
        }
        m_link = Link::Streaming;
        m_consecutiveFailures = 0;
        m_attempts = 0;
        m_backoff = m_options.initialBackoff;
        return connectLocked(m_options.guid);
    }

    void close()
    {
        m_stop = true;
        if (m_wakeFd >= 0) {
            const std::uint64_t one = 1;
            if (::write(m_wakeFd, &one, sizeof one) < 0) {
                // Only fails when the counter is saturated, which already wakes every poll().
            }
        }
        std::unique_lock lock(m_mutex);
        m_wake.notify_all();
        // A grab thread inside poll() still uses the capture descriptor: let it leave first (the
        // eventfd has woken it) so the descriptor is not closed, and maybe reused, under it.
        m_wake.wait(lock, [this] { return m_inPoll == 0; });
        teardownLocked();
    }

    std::expected<CapturedPair, GrabError> grab(std::chrono::milliseconds timeout, Statuses &statuses)
    {
        const Clock::time_point deadline = Clock::now() + timeout;
        std::unique_lock lock(m_mutex);
        for (;;) {
            if (m_stop)
                return closedError();
            if (m_link == Link::Failed)
                return std::unexpected(GrabError{GrabError::Kind::Failed, m_failure});
            if (m_link == Link::Reconnecting) {
                if (auto reconnected = reconnectLocked(lock, deadline, statuses); !reconnected)
                    return std::unexpected(reconnected.error());
                if (m_link != Link::Streaming)
                    continue;
            }

            const int captureFd = m_bus->captureFileDescriptor();
            if (captureFd < 0)
                return failureLocked(GrabError::Kind::Failed, "dc1394: " + m_originGuid + ": no capture descriptor", statuses);

            // Wait without the device mutex, so that close() can get in and wake us.
            ++m_inPoll;
            lock.unlock();
            pollfd fds[2] = {{captureFd, POLLIN, 0}, {m_wakeFd, POLLIN, 0}};
            int ready = 0;
            int pollError = 0;
            do {
                const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
                const int waitMs = static_cast<int>(std::clamp<long long>(left.count(), 0, 1'000'000'000));
                ready = ::poll(fds, 2, waitMs);
                pollError = errno;
            } while (ready < 0 && pollError == EINTR && !m_stop);
            lock.lock();
            --m_inPoll;
            m_wake.notify_all();

            if (m_stop)
                return closedError();
            if (ready < 0) {
                return failureLocked(GrabError::Kind::Failed, std::string("dc1394: poll failed: ") + std::strerror(pollError),
                                     statuses);
            }
            if (ready == 0) {
                return failureLocked(GrabError::Kind::Timeout,
                                     "dc1394: no frame from " + m_originGuid + " within " + std::to_string(timeout.count())
                                         + " ms",
                                     statuses);
            }
            if (!(fds[0].revents & POLLIN) && (fds[0].revents & (POLLERR | POLLHUP | POLLNVAL))) {
                return failureLocked(GrabError::Kind::Failed, "dc1394: " + m_originGuid + ": capture device lost", statuses);
            }

            auto dequeued = m_bus->dequeuePoll();
            if (!dequeued)
                return failureLocked(GrabError::Kind::Failed, dequeued.error(), statuses);
            if (!*dequeued) {
                // Readable but nothing complete yet: wait again for what is left of the timeout.
                if (Clock::now() >= deadline) {
                    return failureLocked(GrabError::Kind::Timeout,
                                         "dc1394: no frame from " + m_originGuid + " within "
                                             + std::to_string(timeout.count()) + " ms",
                                         statuses);
                }
                continue;
            }

            const Dc1394Frame frame = **dequeued;
            const std::string problem = checkFrameLocked(frame);
            if (problem.empty())
                m_raw.assign(frame.image, frame.image + frameBytesLocked());
            // The DMA buffer goes back to the ring at once, whatever the frame held.
            auto enqueued = m_bus->enqueue(frame);
            if (!problem.empty())
                return failureLocked(GrabError::Kind::Failed, problem, statuses);
            if (!enqueued)
                return failureLocked(GrabError::Kind::Failed, enqueued.error(), statuses);

            const BumblebeeDecodeOptions decode = m_decode;
            const cv::Size size = m_size;
            CapturedPair pair;
            pair.origin = m_origin;
            pair.timestampUs = static_cast<std::int64_t>(frame.timestampUs);
            lock.unlock();

            // Decoding touches only this thread's buffers: close() need not wait for it.
            auto decoded = decodeBumblebeeFrame(m_raw, size, decode, m_scratch, m_left, m_right);
            lock.lock();
            if (!decoded)
                return failureLocked(GrabError::Kind::Failed, "dc1394: " + m_originGuid + ": " + decoded.error(), statuses);
            m_consecutiveFailures = 0;
            pair.left = m_left;
            pair.right = m_right;
            return pair;
        }
    }

    std::string description() const
    {
        const std::lock_guard lock(m_mutex);
        if (!m_originGuid.empty())
            return "Bumblebee2 (" + m_origin + ")";
        if (m_options.guid)
            return "Bumblebee2 (dc1394:" + Bumblebee2Camera::formatGuid(*m_options.guid) + ")";
        return "Bumblebee2 (dc1394)";
    }

    std::string calibration() const
    {
        const std::lock_guard lock(m_mutex);
        return m_factory ? m_factory->text : std::string();
    }

    std::string calibrationFile() const
    {
        const std::lock_guard lock(m_mutex);
        return m_factory ? m_factory->file : std::string();
    }

    std::uint64_t guid() const
    {
        const std::lock_guard lock(m_mutex);
        return m_guid;
    }

private:
    enum class Link { Streaming, Reconnecting, Failed };

    static std::unexpected<GrabError> closedError()
    {
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "dc1394: closed"});
    }

    std::size_t frameBytesLocked() const { return std::size_t(m_size.width) * std::size_t(m_size.height) * 2; }

    std::string checkFrameLocked(const Dc1394Frame &frame) const
    {
        const std::string prefix = "dc1394: " + m_originGuid + ": corrupt frame: ";
        if (frame.corrupt)
            return prefix + "libdc1394 flagged it (missing or overrun packets)";
        if (!frame.image)
            return prefix + "no image data";
        if (frame.width != static_cast<std::uint32_t>(m_size.width) || frame.height != static_cast<std::uint32_t>(m_size.height)) {
            return prefix + std::to_string(frame.width) + "x" + std::to_string(frame.height) + ", expected "
                + std::to_string(m_size.width) + "x" + std::to_string(m_size.height);
        }
        if (frame.imageBytes < frameBytesLocked()) {
            return prefix + std::to_string(frame.imageBytes) + " bytes, expected " + std::to_string(frameBytesLocked());
        }
        return {};
    }

    // Counts a timeout or an error; enough of them in a row and the camera is closed, to be
    // opened again by the grabs that follow.
    std::unexpected<GrabError> failureLocked(GrabError::Kind kind, std::string message, Statuses &statuses)
    {
        ++m_consecutiveFailures;
        if (m_options.maxConsecutiveFailures > 0 && m_consecutiveFailures >= m_options.maxConsecutiveFailures) {
            qCWarning(lcDc1394).noquote() << QString::fromStdString(message) << "- reconnecting";
            teardownLocked();
            m_link = Link::Reconnecting;
            m_attempts = 0;
            m_backoff = m_options.initialBackoff;
            m_nextAttempt = Clock::now() + m_backoff;
            m_failure = message;
            statuses.push_back({SourceState::Reconnecting, std::to_string(m_consecutiveFailures) + " failures in a row ("
                                                               + message + "); reconnecting to " + m_originGuid});
        }
        return std::unexpected(GrabError{kind, std::move(message)});
    }

    // One step of the reconnection: waits (interruptibly) for the next attempt, as long as the
    // grab's timeout allows, then tries once. A success leaves m_link Streaming.
    std::expected<void, GrabError> reconnectLocked(std::unique_lock<std::mutex> &lock, Clock::time_point deadline,
                                                   Statuses &statuses)
    {
        if (Clock::now() < m_nextAttempt) {
            m_wake.wait_until(lock, std::min(m_nextAttempt, deadline), [this] { return m_stop.load(); });
            if (m_stop)
                return closedError();
            if (Clock::now() < m_nextAttempt) {
                if (Clock::now() >= deadline)
                    return std::unexpected(GrabError{GrabError::Kind::Timeout, "dc1394: reconnecting to " + m_originGuid + ": " + m_failure});
                return {};
            }
        }
        ++m_attempts;
        auto connected = connectLocked(m_guid);
        if (connected) {
            m_link = Link::Streaming;
            m_consecutiveFailures = 0;
            qCInfo(lcDc1394).noquote() << "reconnected to" << QString::fromStdString(m_originGuid);
            statuses.push_back({SourceState::Streaming, "reconnected to " + m_originGuid});
            return {};
        }
        m_failure = connected.error();
        if (m_options.maxReconnectAttempts > 0 && m_attempts >= m_options.maxReconnectAttempts) {
            m_link = Link::Failed;
            m_failure = "dc1394: gave up on " + m_originGuid + " after " + std::to_string(m_attempts)
                + " reconnection attempts: " + connected.error();
            statuses.push_back({SourceState::Failed, m_failure});
            return std::unexpected(GrabError{GrabError::Kind::Failed, m_failure});
        }
        m_backoff = std::min(m_backoff * 2, m_options.maxBackoff);
        m_nextAttempt = Clock::now() + m_backoff;
        statuses.push_back({SourceState::Reconnecting, "attempt " + std::to_string(m_attempts) + " failed ("
                                                           + connected.error() + "); next in "
                                                           + std::to_string(m_backoff.count()) + " ms"});
        if (Clock::now() >= deadline)
            return std::unexpected(GrabError{GrabError::Kind::Timeout, "dc1394: reconnecting to " + m_originGuid + ": " + m_failure});
        return {};
    }

    std::expected<Dc1394CameraId, std::string> chooseCamera(const std::vector<Dc1394CameraId> &cameras,
                                                            std::optional<std::uint64_t> guid) const
    {
        if (cameras.empty())
            return std::unexpected(noCameraMessage());
        if (guid) {
            const auto found = std::find_if(cameras.begin(), cameras.end(), [&](const auto &id) { return id.guid == *guid; });
            if (found == cameras.end()) {
                return std::unexpected("dc1394: no camera with GUID " + Bumblebee2Camera::formatGuid(*guid)
                                       + " on the IEEE-1394 bus; found: " + describeCameras(cameras));
            }
            if (!isBumblebee2(*found))
                qCWarning(lcDc1394).noquote() << "camera" << QString::fromStdString(describeCamera(*found))
                                              << "does not call itself a Bumblebee2; using it as one";
            return *found;
        }
        std::vector<Dc1394CameraId> bumblebees;
        std::copy_if(cameras.begin(), cameras.end(), std::back_inserter(bumblebees), isBumblebee2);
        if (bumblebees.size() == 1)
            return bumblebees.front();
        if (bumblebees.empty()) {
            return std::unexpected("dc1394: no Bumblebee2 among the IEEE-1394 cameras found: " + describeCameras(cameras)
                                   + "; choose one with dc1394:GUID");
        }
        return std::unexpected("dc1394: " + std::to_string(bumblebees.size())
                               + " Bumblebee2 cameras on the IEEE-1394 bus and no GUID given: " + describeCameras(bumblebees)
                               + "; choose one with dc1394:GUID");
    }

    std::expected<void, std::string> connectLocked(std::optional<std::uint64_t> guid)
    {
        teardownLocked();
        auto cameras = m_bus->enumerateCameras();
        if (!cameras)
            return std::unexpected(noCameraMessage() + ": " + cameras.error());
        auto chosen = chooseCamera(*cameras, guid);
        if (!chosen)
            return std::unexpected(chosen.error());
        auto started = startLocked(*chosen);
        if (!started) {
            teardownLocked();
            return started;
        }
        return {};
    }

    std::expected<void, std::string> startLocked(const Dc1394CameraId &id)
    {
        const std::string guidText = Bumblebee2Camera::formatGuid(id.guid);
        const std::string prefix = "dc1394: " + guidText + ": ";
        auto failed = [&](const std::string &why) { return std::unexpected(prefix + why); };

        if (auto opened = m_bus->openCamera(id.guid, id.unit); !opened)
            return failed(opened.error());
        m_cameraOpen = true;
        if (m_guid != id.guid)
            m_factory.reset(); // another camera: its own calibration
        m_guid = id.guid;
        m_originGuid = guidText;
        m_origin = "dc1394:" + guidText;

        auto format = configureBumblebee2(*m_bus, m_options);
        if (!format)
            return failed(format.error());
        m_size = format->size;
        m_decode = format->decode;

        // Once per camera: a reconnection or a reopen keeps what was read.
        if (!m_factory)
            m_factory = loadFactoryCalibration(*m_bus, m_originGuid, m_options.calibrationFolder);

        if (auto capture = m_bus->setupCapture(std::max<std::uint32_t>(m_options.dmaBuffers, 2)); !capture)
            return failed(capture.error());
        m_capturing = true;
        if (auto on = m_bus->setTransmission(true); !on)
            return failed(on.error());
        m_transmitting = true;
        if (m_bus->captureFileDescriptor() < 0)
            return failed("no capture descriptor to wait on");
        const std::string_view sensor = toString(format->sensor);
        qCInfo(lcDc1394).noquote() << "streaming" << QString::fromStdString(describeCamera(id)) << m_size.width << "x"
                                   << m_size.height << (format->coding == Dc1394Coding::Raw16 ? "RAW16" : "MONO16")
                                   << QString::fromUtf8(sensor.data(), qsizetype(sensor.size()));
        return {};
    }

    // Transmission off, capture stopped, camera freed: in that order, as libdc1394 wants.
    void teardownLocked()
    {
        if (m_transmitting) {
            m_bus->setTransmission(false);
            m_transmitting = false;
        }
        if (m_capturing) {
            m_bus->stopCapture();
            m_capturing = false;
        }
        if (m_cameraOpen) {
            m_bus->closeCamera();
            m_cameraOpen = false;
        }
    }

    const Bumblebee2Options m_options;
    const std::shared_ptr<Dc1394Bus> m_bus;
    const int m_wakeFd; // signalled by close(): ends a poll() on the capture descriptor

    mutable std::mutex m_mutex; // the bus and everything below, except the grab-thread buffers
    std::condition_variable m_wake;
    std::atomic<bool> m_stop{false};
    int m_inPoll = 0;

    bool m_cameraOpen = false;
    bool m_capturing = false;
    bool m_transmitting = false;
    std::uint64_t m_guid = 0;
    std::string m_originGuid;
    std::string m_origin;
    cv::Size m_size;
    BumblebeeDecodeOptions m_decode;

    Link m_link = Link::Streaming;
    int m_consecutiveFailures = 0;
    int m_attempts = 0;
    std::chrono::milliseconds m_backoff;
    Clock::time_point m_nextAttempt;
    std::string m_failure;

    std::optional<Bumblebee2FactoryCalibration> m_factory; // none until read from this camera

    // Used by the grabbing thread only, kept between frames.
    std::vector<std::uint8_t> m_raw;
    BumblebeeScratch m_scratch;
    cv::Mat m_left;
    cv::Mat m_right;
};

Bumblebee2Camera::Bumblebee2Camera(Bumblebee2Options options)
    : m_impl(std::make_unique<Impl>(std::move(options)))
{
}

// The Impl's destructor closes the device without calling the status listener, which may
// already be gone when the camera is destroyed.
Bumblebee2Camera::~Bumblebee2Camera() = default;

std::optional<std::uint64_t> Bumblebee2Camera::parseGuid(std::string_view text)
{
    if (text.starts_with("0x") || text.starts_with("0X"))
        text.remove_prefix(2);
    if (text.empty() || text.size() > 16)
        return std::nullopt;
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
    if (error != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

std::string Bumblebee2Camera::formatGuid(std::uint64_t guid)
{
    char text[20];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(guid));
    return text;
}

std::string Bumblebee2Camera::description() const
{
    return m_impl->description();
}

std::string Bumblebee2Camera::factoryCalibration() const
{
    return m_impl->calibration();
}

std::string Bumblebee2Camera::calibrationFile() const
{
    return m_impl->calibrationFile();
}

std::uint64_t Bumblebee2Camera::guid() const
{
    return m_impl->guid();
}

std::expected<void, std::string> Bumblebee2Camera::openDevice()
{
    reportStatus(SourceState::Searching, "looking for a Bumblebee2 on the IEEE-1394 bus");
    auto opened = m_impl->open();
    if (!opened)
        return opened;
    reportStatus(SourceState::Streaming, description());
    return {};
}

std::expected<CapturedPair, GrabError> Bumblebee2Camera::grabFrame(std::chrono::milliseconds timeout)
{
    Impl::Statuses statuses;
    auto frame = m_impl->grab(timeout, statuses);
    // Reported outside the device lock, so that a listener may call back into the camera.
    for (SourceStatus &status : statuses)
        reportStatus(status.state, std::move(status.message));
    return frame;
}

void Bumblebee2Camera::closeDevice()
{
    m_impl->close();
}

} // namespace stereoavoid
