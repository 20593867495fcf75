#include "core/capture/dc1394/Bumblebee2Camera.h"

#include "core/capture/dc1394/Bumblebee2FactoryCalibration.h"
#include "core/capture/dc1394/Bumblebee2Features.h"
#include "core/capture/dc1394/Bumblebee2Registers.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"
#include "core/capture/dc1394/Dc1394CameraList.h"
#include "core/capture/dc1394/Dc1394Log.h"
#include "core/capture/dc1394/LibDc1394Bus.h"

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <utility>
#include <vector>

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

namespace stereoavoid {

Q_LOGGING_CATEGORY(lcDc1394, "stereoavoid.capture.dc1394", QtInfoMsg)

namespace {

using Clock = std::chrono::steady_clock;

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
        return connectLocked(m_options.guid, SettingsRefusal::FailsOpen);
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

            auto newest = drainToNewestLocked(statuses);
            if (!newest)
                return std::unexpected(newest.error());
            if (!*newest) {
                // Readable but nothing complete yet: wait again for what is left of the timeout.
                if (Clock::now() >= deadline) {
                    return failureLocked(GrabError::Kind::Timeout,
                                         "dc1394: no frame from " + m_originGuid + " within "
                                             + std::to_string(timeout.count()) + " ms",
                                         statuses);
                }
                continue;
            }

            const BumblebeeDecodeOptions decode = m_decode;
            const cv::Size size = m_size;
            CapturedPair pair;
            pair.origin = m_origin;
            pair.timestampUs = static_cast<std::int64_t>(**newest);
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

    long long framesSkipped() const { return m_skipped.load(); }

    // Called from the window's thread: the device mutex is free while the grab thread waits in
    // poll() or decodes, so these run between its short bus calls.
    std::vector<CameraFeatureState> features()
    {
        const std::lock_guard lock(m_mutex);
        std::vector<CameraFeatureState> states;
        for (CameraFeature feature : kCameraFeatures) {
            if (streamingLocked()) {
                states.push_back(readBumblebee2Feature(*m_bus, feature, m_colourStream));
            } else {
                CameraFeatureState state;
                state.feature = feature;
                state.unavailableReason = notStreamingLocked();
                states.push_back(std::move(state));
            }
        }
        return states;
    }

    std::expected<void, std::string> setFeature(CameraFeature feature, const CameraFeatureValue &value)
    {
        const std::lock_guard lock(m_mutex);
        if (!streamingLocked())
            return std::unexpected(std::string(bumblebee2FeatureName(feature)) + ": " + notStreamingLocked());
        if (auto set = setBumblebee2Feature(*m_bus, feature, value, m_colourStream); !set)
            return set;
        // Kept, so that a reconnection puts it back.
        bumblebee2Setting(m_settings, feature) = value;
        return {};
    }

private:
    enum class Link { Streaming, Reconnecting, Failed };

    static std::unexpected<GrabError> closedError()
    {
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "dc1394: closed"});
    }

    // A refused setting ends the first open (the user named it); after a reconnection it is only
    // logged, since the same settings were accepted before and the stream matters more.
    enum class SettingsRefusal { FailsOpen, Logged };

    std::size_t frameBytesLocked() const { return std::size_t(m_size.width) * std::size_t(m_size.height) * 2; }

    bool streamingLocked() const { return m_transmitting && m_link == Link::Streaming && !m_stop; }

    std::string notStreamingLocked() const
    {
        if (m_link == Link::Reconnecting)
            return "the camera is reconnecting (" + m_failure + ")";
        if (m_link == Link::Failed)
            return m_failure;
        return "the camera is not open";
    }

    // Takes every filled buffer off the DMA ring and keeps the newest good one: POLL hands out
    // the oldest first, so a consumer slower than the camera would otherwise fall ever further
    // behind. Older buffers go back at once and count as skipped; a corrupt frame is never the one
    // kept. Drains until POLL has nothing, since juju reports frames_behind as 0. Gives the kept
    // frame's timestamp (its pixels in m_raw), or nothing when no frame was complete.
    std::expected<std::optional<std::uint64_t>, GrabError> drainToNewestLocked(Statuses &statuses)
    {
        std::optional<Dc1394Frame> kept;
        std::string corruption; // the last corrupt frame's, for when no good one came
        std::string failure;
        long long passedOver = 0;
        // Enough for the whole ring twice: frames cannot arrive as fast as they are dequeued.
        const std::uint32_t limit = 2 * m_ringSize + 1;
        for (std::uint32_t taken = 0; taken < limit && failure.empty(); ++taken) {
            auto dequeued = m_bus->dequeuePoll();
            if (!dequeued) {
                failure = dequeued.error();
                break;
            }
            if (!*dequeued)
                break;
            const Dc1394Frame frame = **dequeued;
            std::optional<Dc1394Frame> older;
            if (std::string problem = checkFrameLocked(frame); problem.empty()) {
                older = std::exchange(kept, frame);
            } else {
                corruption = std::move(problem);
                older = frame;
            }
            if (older) {
                ++passedOver;
                if (auto back = m_bus->enqueue(*older); !back)
                    failure = back.error();
            }
        }
        std::optional<std::uint64_t> timestamp;
        if (kept) {
            m_raw.assign(kept->image, kept->image + frameBytesLocked());
            timestamp = kept->timestampUs;
            if (auto back = m_bus->enqueue(*kept); !back && failure.empty())
                failure = back.error();
        }
        if (!failure.empty())
            return failureLocked(GrabError::Kind::Failed, failure, statuses);
        if (!kept) {
            if (!corruption.empty())
                return failureLocked(GrabError::Kind::Failed, corruption, statuses);
            return std::optional<std::uint64_t>{};
        }
        if (passedOver > 0) {
            m_skipped += passedOver;
            qCDebug(lcDc1394) << "skipped" << passedOver << "older frames for the newest";
        }
        return timestamp;
    }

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
        auto connected = connectLocked(m_guid, SettingsRefusal::Logged);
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

    std::expected<void, std::string> connectLocked(std::optional<std::uint64_t> guid, SettingsRefusal refusal)
    {
        teardownLocked();
        auto cameras = m_bus->enumerateCameras();
        if (!cameras)
            return std::unexpected(noDc1394CameraMessage() + ": " + cameras.error());
        auto chosen = chooseBumblebee2(*cameras, guid);
        if (!chosen)
            return std::unexpected(chosen.error());
        auto started = startLocked(*chosen, refusal);
        if (!started) {
            teardownLocked();
            return started;
        }
        return {};
    }

    std::expected<void, std::string> startLocked(const Dc1394CameraId &id, SettingsRefusal refusal)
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
        m_colourStream = format->coding == Dc1394Coding::Raw16;

        // A camera that was unplugged comes back with its power-on defaults: the operator's
        // settings go back in on every connection.
        if (auto applied = applyBumblebee2Settings(*m_bus, m_settings, m_colourStream); !applied) {
            if (refusal == SettingsRefusal::FailsOpen)
                return failed(applied.error());
            qCWarning(lcDc1394).noquote() << "camera setting not restored:" << QString::fromStdString(applied.error());
        }

        // Once per camera: a reconnection or a reopen keeps what was read.
        if (!m_factory)
            m_factory = loadFactoryCalibration(*m_bus, m_originGuid, m_options.calibrationFolder);

        if (auto capture = m_bus->setupCapture(m_ringSize); !capture)
            return failed(capture.error());
        m_capturing = true;
        if (auto on = m_bus->setTransmission(true); !on)
            return failed(on.error());
        m_transmitting = true;
        if (m_bus->captureFileDescriptor() < 0)
            return failed("no capture descriptor to wait on");
        const std::string_view sensor = toString(format->sensor);
        qCInfo(lcDc1394).noquote() << "streaming" << QString::fromStdString(describeDc1394Camera(id)) << m_size.width << "x"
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
    const std::uint32_t m_ringSize = std::max<std::uint32_t>(m_options.dmaBuffers, 2);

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
    bool m_colourStream = false;
    CameraSettings m_settings = m_options.camera; // then each change accepted since
    std::atomic<long long> m_skipped{0};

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

long long Bumblebee2Camera::framesSkipped() const
{
    return m_impl->framesSkipped();
}

std::vector<CameraFeatureState> Bumblebee2Camera::cameraFeatures()
{
    return m_impl->features();
}

std::expected<void, std::string> Bumblebee2Camera::setCameraFeature(CameraFeature feature, const CameraFeatureValue &value)
{
    return m_impl->setFeature(feature, value);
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
