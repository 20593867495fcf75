#pragma once

#include "core/pipeline/FrameAnalyzer.h"
#include "core/settings/Settings.h"
#include "core/capture/FrameSource.h"
#include "core/capture/SessionRecorder.h"
#include "core/pipeline/LatestSlot.h"

#include <QObject>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace stereoavoid {

// Counters and timings that come with every result.
struct PipelineMeasurements {
    // Blocked in the source's grab(): waiting for the camera's or a paced file's next frame, and
    // the source reading it out (FrameSource does not report those apart). The work that
    // follows is in the frame's timings (rectify, match, decide).
    double waitMs = 0.0;
    // A fresh frame's way from its arrival (its capture timestamp) to resultReady, on the
    // pipeline's clock: latencyMs = queuedMs + processingMs + deliveryMs. Zero for a re-decision.
    double queuedMs = 0.0;     // arrival to the start of its processing: behind the frame in progress, if any
    double processingMs = 0.0; // on the processing thread: its stages and the work between them
    double stagesMs = 0.0;     // the sum of its stage timings (all of timingsMs but the source's "wait")
    double deliveryMs = 0.0;   // processed to resultReady: the hand-over to the owner's thread
    double latencyMs = 0.0;    // capture timestamp to resultReady
    long long processed = 0;      // frames that became results
    long long droppedFrames = 0;  // captured, replaced by a newer one before processing
    long long droppedResults = 0; // results replaced before the consumer took them
    long long skippedFrames = 0;  // the source's own: delivered by the camera, never grabbed
    bool recording = false;
    long long notRecorded = 0; // of the recording in progress (or the last): left out, its queue full
};

struct PipelineResult {
    FrameResult frame;
    PipelineMeasurements measurements;
    bool decisionOnly = false; // re-decided on the last map after a decision parameter changed
};

// Capture on one thread, processing (rectify, match, statistics, decisions) on another, results
// to the owner's thread as values. The latest item wins at every stage: a stage holds at most one
// pending item and counts what it drops, so that a frame waits for the one in progress at most
// and its result leaves within its own processing time and one frame interval of its arrival
// (docs/architecture.md, "Threads"). Settings are complete values applied between frames;
// a change of decision parameters alone re-decides the last map at once. Once stop() or
// setSource() (called on the owner's thread) has returned, nothing of the old run or source
// reaches the owner: no result, no error, no end, and no status of an old source.
class Pipeline : public QObject
{
    Q_OBJECT

public:
    explicit Pipeline(QObject *parent = nullptr);
    ~Pipeline() override;

    // Takes effect for the next frame. Errors (a bad matcher parameter) leave the old settings.
    std::expected<void, std::string> setSettings(const Settings &settings);
    Settings settings() const;
    void setCalibration(std::optional<StereoCalibration> calibration);

    // Replaces the source, also while running; the pipeline opens it if it is not open. A source
    // opened before it came here has its current status announced.
    void setSource(std::unique_ptr<FrameSource> source);

    // LatestWins (live use): stale frames and results are dropped so that what is shown is the
    // newest. EveryFrame (offline runs over files): capture waits for processing and processing
    // for delivery, so that every frame becomes a result; the source is asked for a frame only
    // when processing has room for it, so that a frame waits behind the one in progress alone.
    enum class Delivery { LatestWins, EveryFrame };
    void setDelivery(Delivery delivery) { m_delivery = delivery; }
    // Capture ends (sourceEnded) after this many frames; < 0: no limit.
    void setFrameLimit(long long frames) { m_frameLimit = frames; }
    // Microseconds since the Unix epoch on the capture timestamps' clock (the system clock), read
    // on every thread to time a frame's way (PipelineMeasurements); tests set the time. Before start().
    using Clock = std::function<std::int64_t()>;
    void setClock(Clock clock) { m_clock = std::move(clock); }

    // Raw pairs, as captured, into a session folder (see SessionRecorder), written on the
    // recorder's thread: capture never waits for it (EveryFrame: it waits for room in its queue,
    // so that every frame is recorded). A failed write stops the recording with
    // recordingStopped(), and nothing else.
    std::expected<void, std::string> startRecording(const QString &folder);
    // For tests (a slow writer) and tuning; from the next startRecording() on.
    void setRecorderOptions(SessionRecorder::Options options) { m_recorder.setOptions(std::move(options)); }
    // Writes what is queued, within a bound; returns the number of queued frames abandoned.
    long long stopRecording();
    bool isRecording() const;

    // Closed loop: a source with a robot (a simulated course) is driven by each frame's
    // suggestion on the processing thread, before its next frame is taken, with this hysteresis
    // (in the source's own time) and the operator's STOP.
    void setDriveHold(StabilizerOptions hold);
    void setOperatorStop(bool stopped) { m_operatorStop = stopped; }

    // No frame waiting, none being processed, no result undelivered.
    bool isIdle() const;
    bool isRunning() const { return m_running.load(); }
    bool isPaused() const { return m_paused.load(); }

public slots:
    void start();
    // Bounded: the source is closed first so that a grab waiting on it returns.
    void stop();
    void pause();
    void resume();
    // While paused: capture and process exactly one more frame; it always becomes a result.
    void step();

signals:
    void resultReady(const stereoavoid::PipelineResult &result);
    void sourceStatusChanged(const stereoavoid::SourceStatus &status);
    void sourceEnded(const QString &message);
    void errorOccurred(const QString &message);
    void recordingStopped(const QString &message);

private:
    // What goes to the owner carries the generation it belongs to. stop() and setSource() begin
    // a new one; the owner's thread drops anything of an older one.
    struct Job {
        CapturedPair pair;
        double waitMs = 0.0;
        std::uint64_t generation = 0;
        long long skipped = 0; // by the source until this frame
        std::shared_ptr<FrameSource> source; // whose robot the frame's suggestion drives, if it has one
    };
    struct StampedResult {
        PipelineResult result;
        std::uint64_t generation = 0;
        std::int64_t processedUs = 0; // on m_clock, for a fresh frame's delivery time
    };
    // A signal other than a result, waiting for the owner's thread; kept in order.
    struct Message {
        enum class Kind { Status, Ended, Error, RecordingStopped };
        Kind kind = Kind::Error;
        QString text;
        SourceStatus status;
        std::uint64_t generation = 0; // of the source for a status, of the run otherwise
    };

    void captureLoop(std::stop_token stop);
    void processLoop(std::stop_token stop);
    void stopCapture();
    void startCapture();
    void beginGeneration();
    void publish(PipelineResult result, std::uint64_t generation, std::int64_t processedUs = 0);
    void post(Message message);
    void notify(Message::Kind kind, const QString &text, std::uint64_t generation);
    void announceStatus(const SourceStatus &status, std::uint64_t sourceGeneration);
    void deliver();
    void deliverMessages();
    void countInto(PipelineMeasurements &measurements) const;
    void drive(const Job &job, Direction suggestion);

    Clock m_clock;
    mutable std::mutex m_mutex; // guards the fields below it that are shared across threads
    Settings m_settings;
    std::optional<StereoCalibration> m_calibration;
    bool m_settingsChanged = false;
    bool m_decisionChanged = false;
    bool m_calibrationChanged = false;
    bool m_sourceChanged = false;
    StabilizerOptions m_driveHold;
    std::optional<FrameResult> m_lastFrame; // for decision-only changes; of this generation only
    std::optional<Job> m_lastJob;           // for matcher changes while paused; likewise
    std::atomic<std::uint64_t> m_generation{0};       // results, errors, the end; new at stop() and setSource()
    std::atomic<std::uint64_t> m_sourceGeneration{0}; // status messages; new at setSource()

    std::shared_ptr<FrameSource> m_source;
    LatestSlot<Job> m_frames;
    LatestSlot<StampedResult> m_results;
    std::atomic<bool> m_deliveryPending{false};
    std::mutex m_messagesMutex;
    std::vector<Message> m_messages;

    std::atomic<Delivery> m_delivery{Delivery::LatestWins};
    std::atomic<long long> m_frameLimit{-1};
    std::atomic<bool> m_running{false};
    std::atomic<bool> m_paused{false};
    std::atomic<bool> m_operatorStop{false};
    std::atomic<int> m_stepsRequested{0};
    std::mutex m_pauseMutex;
    std::condition_variable m_pauseChanged;

    std::atomic<long long> m_processed{0};
    std::atomic<int> m_inFlight{0}; // frames put and not yet turned into a result or an error
    std::atomic<long long> m_skippedFrames{0}; // by the current source, for re-decisions
    SessionRecorder m_recorder; // thread-safe on its own: no lock here may wait for the disk
    std::jthread m_captureThread;
    std::jthread m_processThread;
};

} // namespace stereoavoid

Q_DECLARE_METATYPE(stereoavoid::PipelineResult)
Q_DECLARE_METATYPE(stereoavoid::SourceStatus)
