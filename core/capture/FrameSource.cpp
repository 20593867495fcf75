#include "core/capture/FrameSource.h"

namespace stereoavoid {

std::string_view toString(SourceState state)
{
    switch (state) {
    case SourceState::Closed: return "closed";
    case SourceState::Searching: return "searching";
    case SourceState::Streaming: return "streaming";
    case SourceState::Reconnecting: return "reconnecting";
    case SourceState::Failed: return "failed";
    }
    return "unknown";
}

std::expected<void, std::string> FrameSource::open()
{
    if (m_open)
        return {};
    m_nextSequence = 0;
    auto opened = openDevice();
    if (!opened) {
        reportStatus(SourceState::Failed, opened.error());
        return opened;
    }
    m_open = true;
    return {};
}

std::expected<CapturedPair, GrabError> FrameSource::grab(std::chrono::milliseconds timeout)
{
    if (!m_open)
        return std::unexpected(GrabError{GrabError::Kind::Failed, description() + ": not open"});
    auto frame = grabFrame(timeout);
    if (!frame)
        return frame;
    frame->sequence = m_nextSequence++;
    if (frame->timestampUs == 0) {
        frame->timestampUs = std::chrono::duration_cast<std::chrono::microseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count();
    }
    return frame;
}

void FrameSource::close()
{
    if (!m_open.exchange(false))
        return;
    closeDevice();
    reportStatus(SourceState::Closed);
}

void FrameSource::setStatusListener(StatusListener listener)
{
    const std::lock_guard lock(m_statusMutex);
    m_listener = std::move(listener);
}

SourceStatus FrameSource::status() const
{
    const std::lock_guard lock(m_statusMutex);
    return m_status;
}

void FrameSource::reportStatus(SourceState state, std::string message)
{
    StatusListener listener;
    SourceStatus status{state, std::move(message)};
    {
        const std::lock_guard lock(m_statusMutex);
        m_status = status;
        listener = m_listener;
    }
    if (listener)
        listener(status);
}

} // namespace stereoavoid
