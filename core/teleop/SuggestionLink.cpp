#include "core/teleop/SuggestionLink.h"

namespace stereoavoid {

namespace {

constexpr int kTickMs = 20; // the stop comes at most this late after its time
const QString kOperatorStop = QString::fromLatin1(kOperatorStopReason);

} // namespace

SuggestionLink::SuggestionLink(QObject *parent, TeleopClock clock) : QObject(parent), m_clock(std::move(clock))
{
    qRegisterMetaType<TeleopState>();
    m_lastResultMs = m_clock.monotonicMs();
    connect(&m_ticker, &QTimer::timeout, this, &SuggestionLink::tick);
    m_ticker.start(kTickMs);
}

SuggestionLink::~SuggestionLink()
{
    closeStream(); // without stateChanged: its receivers may be half destroyed
}

std::expected<void, std::string> SuggestionLink::setOptions(const TeleopOptions &options)
{
    if (options.staleMs < kMinStaleMs || options.staleMs > kMaxStaleMs)
        return std::unexpected("a watchdog of " + std::to_string(options.staleMs) + " ms cannot be used; allowed: "
                               + std::to_string(kMinStaleMs) + " to " + std::to_string(kMaxStaleMs) + " ms");
    m_options = options;
    m_stabilizer.setOptions(options.hold);
    return {};
}

std::expected<void, std::string> SuggestionLink::startStreaming(const std::string &hostAndPort)
{
    auto opened = SuggestionStream::open(hostAndPort);
    if (!opened)
        return std::unexpected(opened.error());
    m_stream = std::move(*opened);
    m_target = hostAndPort;
    m_sent = 0;
    m_state.lastSent.reset();
    if (m_state.stopping())
        sendStop(); // a new receiver learns at once that the robot must stand
    emit stateChanged(m_state);
    return {};
}

void SuggestionLink::stopStreaming()
{
    if (!m_stream)
        return;
    closeStream();
    emit stateChanged(m_state);
}

void SuggestionLink::closeStream()
{
    if (!m_stream)
        return;
    // The robot's last word from us is stop, never the direction it happened to be told last.
    const QString reason = m_state.reason;
    m_state.reason = QStringLiteral("stream closed");
    sendStop();
    m_state.reason = reason;
    m_stream.reset();
    m_target.clear();
    m_state.lastSent.reset();
}

void SuggestionLink::feed(const FrameResult &frame, double latencyMs)
{
    const FrameReport &r = frame.report;
    m_lastResultMs = m_clock.monotonicMs();
    m_state.sequence = r.frame;
    m_state.raw = r.decision.suggestion;
    m_state.held = m_stabilizer.update(r.decision.suggestion, frame.captureTimestampUs / 1000);
    m_state.stopped = false;
    m_state.method = r.parameters.method;
    m_state.reason = m_state.operatorStop ? kOperatorStop : QString();
    if (m_stream && !m_state.operatorStop) {
        SuggestionMessage m = messageFor(frame);
        m.latencyMs = latencyMs;
        send(std::move(m));
    }
    emit stateChanged(m_state);
}

void SuggestionLink::switchMethod(const FrameResult &redecided)
{
    const FrameReport &r = redecided.report;
    m_state.method = r.parameters.method;
    if (m_state.sequence < 0) {
        emit stateChanged(m_state);
        return; // nothing was told yet: the next fresh result says it
    }
    m_stabilizer.reset();
    m_state.raw = r.decision.suggestion;
    m_state.held = m_stabilizer.update(r.decision.suggestion, redecided.captureTimestampUs / 1000);
    if (m_stream && !m_state.stopping())
        send(messageFor(redecided));
    emit stateChanged(m_state);
}

void SuggestionLink::reset()
{
    // A watchdog stop stays until the new source's first result: the robot stands meanwhile.
    m_stabilizer.reset();
    m_lastResultMs = m_clock.monotonicMs();
    m_state.sequence = -1;
    m_state.raw.reset();
    m_state.held.reset();
    emit stateChanged(m_state);
}

void SuggestionLink::setOperatorStop(bool latched)
{
    if (latched == m_state.operatorStop)
        return;
    m_state.operatorStop = latched;
    if (latched) {
        m_state.reason = kOperatorStop;
        sendStop();
    } else {
        // The way back from stop goes through the hysteresis like any other change.
        m_stabilizer.reset();
        if (m_state.held)
            m_state.held = m_stabilizer.update(Direction::Stop, 0); // a first update: no time to hold
        m_state.reason = m_state.stopped ? m_watchdogReason : QString();
    }
    emit stateChanged(m_state);
}

void SuggestionLink::tick()
{
    const std::int64_t now = m_clock.monotonicMs();
    if (!m_state.stopped && now - m_lastResultMs >= m_options.staleMs) {
        m_state.stopped = true;
        m_watchdogReason = QStringLiteral("no fresh result for %1 ms").arg(now - m_lastResultMs);
        if (!m_state.operatorStop)
            m_state.reason = m_watchdogReason;
        sendStop();
        emit watchdogFired(m_watchdogReason);
        emit stateChanged(m_state);
        return;
    }
    if (m_stream && m_state.stopping() && now - m_lastStopMs >= kStopRepeatMs) {
        sendStop();
        emit stateChanged(m_state);
    }
}

SuggestionMessage SuggestionLink::messageFor(const FrameResult &frame) const
{
    const FrameReport &r = frame.report;
    SuggestionMessage m;
    m.sequence = r.frame;
    m.timestampUs = frame.captureTimestampUs;
    m.suggestion = std::string(toString(*m_state.held));
    m.raw = std::string(toString(r.decision.suggestion));
    m.method = std::string(toString(r.parameters.method));
    m.windows = r.decision.summaries;
    return m;
}

void SuggestionLink::sendStop()
{
    if (!m_stream)
        return;
    SuggestionMessage m;
    m.sequence = m_state.sequence;
    m.suggestion = "stop";
    m.reason = m_state.reason.toStdString();
    m.method = std::string(toString(m_state.method));
    m.hasWindows = false;
    send(std::move(m));
    m_lastStopMs = m_clock.monotonicMs();
}

void SuggestionLink::send(SuggestionMessage message)
{
    message.datagram = m_sent + 1;
    message.sentUnixMs = m_clock.unixMs();
    if (auto sent = m_stream->send(message); !sent) {
        emit streamError(QString::fromStdString(sent.error()));
        return;
    }
    ++m_sent;
    m_state.lastSent = SentDatagram{message.datagram, message.sequence, message.suggestion, message.reason,
                                    message.sentUnixMs, m_clock.monotonicMs()};
}

} // namespace stereoavoid
