#pragma once

#include "core/pipeline/FrameAnalyzer.h"
#include "core/teleop/SuggestionStabilizer.h"
#include "core/teleop/SuggestionStream.h"

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>

#include <expected>
#include <memory>
#include <optional>
#include <string>

namespace stereoavoid {

struct TeleopOptions {
    StabilizerOptions hold;   // --hold-frames, --hold-ms
    std::int64_t staleMs = 0; // --stale-ms; 0: no watchdog
    bool operator==(const TeleopOptions &o) const
    {
        return hold.holdFrames == o.hold.holdFrames && hold.holdMs == o.hold.holdMs && staleMs == o.staleMs;
    }
};

// What the operator and the robot are told at this moment.
struct TeleopState {
    long long sequence = -1;        // frame of the last fresh result; -1: none yet
    std::optional<Direction> raw;   // that frame's suggestion (the selected method's)
    std::optional<Direction> held;  // after hysteresis: what the robot is told to do
    bool stopped = false;           // the watchdog fired: the robot is told "stop"
    QString reason;                 // why it stopped
    DecisionMethod method = DecisionMethod::Multi;
};

// The teleoperation side of the suggestions, the same in the window and in headless runs:
// hysteresis on the raw suggestion, a watchdog that says "stop" when no fresh result comes in
// time (and recovers by itself), and, when asked, the suggestion stream to the robot. Lives on
// the owner's thread, which feeds it each fresh result.
class SuggestionLink : public QObject
{
    Q_OBJECT

public:
    explicit SuggestionLink(QObject *parent = nullptr);
    ~SuggestionLink() override;

    void setOptions(const TeleopOptions &options);
    const TeleopOptions &options() const { return m_options; }
    // For the "stop" message before any frame has come.
    void setMethod(DecisionMethod method) { m_state.method = method; }

    // Sends one datagram per fresh result (and per stop) to HOST:PORT from now on. An error
    // (not HOST:PORT, a host that does not resolve) leaves the stream as it was.
    std::expected<void, std::string> startStreaming(const std::string &hostAndPort);
    void stopStreaming();
    bool isStreaming() const { return m_stream != nullptr; }
    const std::string &target() const { return m_target; }
    long long datagramsSent() const { return m_sent; }

    // One fresh result: not a decision-only re-run of an old frame, which says nothing about
    // whether the camera still delivers.
    void feed(const FrameResult &frame, double latencyMs);
    // Another source: the hysteresis starts over and the watchdog counts from now.
    void reset();
    // The operator chose another method and the last frame was decided again with it: its
    // outcome is held at once (the hysteresis damps the camera, not the operator). It is not a
    // fresh result: the watchdog's clock and a stop stay as they are.
    void switchMethod(const FrameResult &redecided);
    const TeleopState &state() const { return m_state; }

signals:
    void stateChanged(const stereoavoid::TeleopState &state);
    void watchdogFired(const QString &reason);
    void streamError(const QString &message);

private:
    void checkWatchdog();
    // The datagram of a result, with the held suggestion in force.
    SuggestionMessage messageFor(const FrameResult &frame) const;
    void send(const SuggestionMessage &message);

    TeleopOptions m_options;
    SuggestionStabilizer m_stabilizer;
    TeleopState m_state;
    std::unique_ptr<SuggestionStream> m_stream;
    std::string m_target;
    long long m_sent = 0;
    QElapsedTimer m_sinceResult;
    QTimer m_watchdog;
};

} // namespace stereoavoid

Q_DECLARE_METATYPE(stereoavoid::TeleopState)
