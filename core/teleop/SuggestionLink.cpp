#include "core/teleop/SuggestionLink.h"

#include <algorithm>

namespace stereoavoid {

SuggestionLink::SuggestionLink(QObject *parent) : QObject(parent)
{
    qRegisterMetaType<TeleopState>();
    m_sinceResult.start();
    connect(&m_watchdog, &QTimer::timeout, this, &SuggestionLink::checkWatchdog);
}

SuggestionLink::~SuggestionLink() = default;

void SuggestionLink::setOptions(const TeleopOptions &options)
{
    m_options = options;
    m_stabilizer.setOptions(options.hold);
    if (options.staleMs > 0) {
        // A quarter of the limit: "stop" comes at most 25 % late.
        m_watchdog.start(static_cast<int>(std::max<std::int64_t>(10, options.staleMs / 4)));
    } else {
        m_watchdog.stop();
        if (m_state.stopped) {
            m_state.stopped = false;
            m_state.reason.clear();
            emit stateChanged(m_state);
        }
    }
}

std::expected<void, std::string> SuggestionLink::startStreaming(const std::string &hostAndPort)
{
    auto opened = SuggestionStream::open(hostAndPort);
    if (!opened)
        return std::unexpected(opened.error());
    m_stream = std::move(*opened);
    m_target = hostAndPort;
    m_sent = 0;
    return {};
}

void SuggestionLink::stopStreaming()
{
    m_stream.reset();
    m_target.clear();
}

void SuggestionLink::feed(const FrameResult &frame, double latencyMs)
{
    const FrameReport &r = frame.report;
    m_sinceResult.restart();
    m_state.sequence = r.frame;
    m_state.raw = r.decision.suggestion;
    m_state.held = m_stabilizer.update(r.decision.suggestion, frame.captureTimestampUs / 1000);
    m_state.stopped = false;
    m_state.reason.clear();
    m_state.method = r.parameters.method;
    if (m_stream) {
        SuggestionMessage m = messageFor(frame);
        m.latencyMs = latencyMs;
        send(m);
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
    if (m_stream && !m_state.stopped)
        send(messageFor(redecided));
    emit stateChanged(m_state);
}

void SuggestionLink::reset()
{
    m_stabilizer.reset();
    m_sinceResult.restart();
    m_state.sequence = -1;
    m_state.raw.reset();
    m_state.held.reset();
    m_state.stopped = false;
    m_state.reason.clear();
    emit stateChanged(m_state);
}

void SuggestionLink::checkWatchdog()
{
    if (m_options.staleMs <= 0 || m_state.stopped || m_sinceResult.elapsed() < m_options.staleMs)
        return;
    m_state.stopped = true;
    m_state.reason = QStringLiteral("no fresh result for %1 ms").arg(m_sinceResult.elapsed());
    if (m_stream) {
        SuggestionMessage m;
        m.sequence = m_state.sequence;
        m.suggestion = "stop";
        m.reason = m_state.reason.toStdString();
        m.method = std::string(toString(m_state.method));
        send(m);
    }
    emit watchdogFired(m_state.reason);
    emit stateChanged(m_state);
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

void SuggestionLink::send(const SuggestionMessage &message)
{
    if (auto sent = m_stream->send(message); !sent)
        emit streamError(QString::fromStdString(sent.error()));
    else
        ++m_sent;
}

} // namespace stereoavoid
