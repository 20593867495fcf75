#pragma once

#include "core/pipeline/FrameAnalyzer.h"
#include "core/decision/SuggestionStabilizer.h"
#include "core/teleop/SuggestionStream.h"
#include "core/teleop/TeleopClock.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <expected>
#include <memory>
#include <optional>
#include <string>

namespace stereoavoid {

// The watchdog is always on (SPEC 5): --stale-ms from 50 to 10000, 500 by default.
inline constexpr std::int64_t kDefaultStaleMs = 500;
inline constexpr std::int64_t kMinStaleMs = 50;
inline constexpr std::int64_t kMaxStaleMs = 10000;
// While stale or stopped by the operator, "stop" goes out again this often: one lost datagram
// must not leave the robot on its last command.
inline constexpr std::int64_t kStopRepeatMs = 100;
// The `reason` of the stops the operator's STOP sends.
inline constexpr char kOperatorStopReason[] = "operator STOP";

struct TeleopOptions {
    StabilizerOptions hold;                 // --hold-frames, --hold-ms
    std::int64_t staleMs = kDefaultStaleMs; // --stale-ms
    bool operator==(const TeleopOptions &o) const
    {
        return hold.holdFrames == o.hold.holdFrames && hold.holdMs == o.hold.holdMs && staleMs == o.staleMs;
    }
};

// One datagram as sent.
struct SentDatagram {
    long long datagram = 0;   // its number: 1 for the first of a stream
    long long sequence = -1;  // the frame it is about (the last one there was, for a stop)
    std::string suggestion;   // what the robot was told
    std::string reason;       // why "stop", when it is one
    std::int64_t sentUnixMs = 0;
    std::int64_t sentMonotonicMs = 0;
};

// What the operator and the robot are told at this moment.
struct TeleopState {
    long long sequence = -1;        // frame of the last fresh result; -1: none yet
    std::optional<Direction> raw;   // that frame's suggestion (the selected method's)
    std::optional<Direction> held;  // after hysteresis: what the robot is told to do
    bool stopped = false;           // the watchdog fired: the robot is told "stop"
    bool operatorStop = false;      // the operator's STOP is latched: the robot is told "stop"
    QString reason;                 // why it stopped (the watchdog's or the operator's)
    DecisionMethod method = DecisionMethod::Multi;
    std::optional<SentDatagram> lastSent; // the last datagram of the stream; none while not streaming

    // The robot is told "stop", whatever the results say.
    bool stopping() const { return stopped || operatorStop; }
};

// The teleoperation side of the suggestions, the same in the window and in headless runs:
// hysteresis on the raw suggestion, a watchdog that says "stop" when no fresh result comes in
// time (and recovers by itself), the operator's latched STOP, and, when asked, the suggestion
// stream to the robot. Fails safe (SPEC 5): while stale or stopped by the operator, "stop" is
// sent again every 100 ms; a change to rotate or stop is never held. Lives on the owner's
// thread, which feeds it each fresh result; a timer there calls tick().
class SuggestionLink : public QObject
{
    Q_OBJECT

public:
    explicit SuggestionLink(QObject *parent = nullptr, TeleopClock clock = TeleopClock::system());
    ~SuggestionLink() override;

    // Refuses a watchdog outside 50..10000 ms, naming the range; the options stay as they were.
    std::expected<void, std::string> setOptions(const TeleopOptions &options);
    const TeleopOptions &options() const { return m_options; }
    // For the "stop" message before any frame has come.
    void setMethod(DecisionMethod method) { m_state.method = method; }

    // Sends one datagram per fresh result (and per stop) to HOST:PORT from now on. An error
    // (not HOST:PORT, a host that does not resolve) leaves the stream as it was.
    std::expected<void, std::string> startStreaming(const std::string &hostAndPort);
    // Sends a last "stop" (reason "stream closed") first; so does the destructor.
    void stopStreaming();
    bool isStreaming() const { return m_stream != nullptr; }
    const std::string &target() const { return m_target; }
    long long datagramsSent() const { return m_sent; }

    // One fresh result: not a decision-only re-run of an old frame, which says nothing about
    // whether the camera still delivers.
    void feed(const FrameResult &frame, double latencyMs);
    // Another source: the hysteresis starts over and the watchdog counts from now. An operator's
    // STOP stays latched.
    void reset();
    // The operator chose another method and the last frame was decided again with it: its
    // outcome is held at once (the hysteresis damps the camera, not the operator). It is not a
    // fresh result: the watchdog's clock and a stop stay as they are.
    void switchMethod(const FrameResult &redecided);
    // The operator's STOP: latched, "stop" at once and every 100 ms whatever the results, until
    // released; after the release the way back from stop is held like any other change.
    void setOperatorStop(bool latched);
    bool operatorStop() const { return m_state.operatorStop; }
    // Fires the watchdog and repeats "stop" when due, by the injected clock. A timer calls it
    // every 20 ms; tests with a scripted clock call it themselves.
    void tick();
    const TeleopState &state() const { return m_state; }

signals:
    void stateChanged(const stereoavoid::TeleopState &state);
    void watchdogFired(const QString &reason);
    void streamError(const QString &message);

private:
    // The datagram of a result, with the held suggestion in force.
    SuggestionMessage messageFor(const FrameResult &frame) const;
    void sendStop();
    void closeStream();
    void send(SuggestionMessage message);

    TeleopClock m_clock;
    TeleopOptions m_options;
    SuggestionStabilizer m_stabilizer;
    TeleopState m_state;
    std::unique_ptr<SuggestionStream> m_stream;
    std::string m_target;
    long long m_sent = 0;
    std::int64_t m_lastResultMs = 0; // monotonic: the last fresh result, or the last reset
    std::int64_t m_lastStopMs = 0;   // monotonic: the last "stop" sent
    QString m_watchdogReason;
    QTimer m_ticker;
};

} // namespace stereoavoid

Q_DECLARE_METATYPE(stereoavoid::TeleopState)
