#include "core/pipeline/Pipeline.h"

#include "core/settings/SettingsCheck.h"
#include "core/stereo/Rectifier.h"

#include "core/base/Stopwatch.h"

#include <QLoggingCategory>
#include <QMetaObject>

#include <chrono>
#include <utility>

// Filtered with QT_LOGGING_RULES or --log-rules ("stereoavoid.*.debug=true").
Q_LOGGING_CATEGORY(lcPipeline, "stereoavoid.pipeline", QtInfoMsg)

namespace stereoavoid {

namespace {

std::int64_t systemClockUs()
{
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

double millisecondsBetween(std::int64_t fromUs, std::int64_t toUs)
{
    return double(toUs - fromUs) / 1000.0;
}

// The frame's work, without the source's wait that came before its arrival.
double stageSumMs(const FrameReport &report)
{
    double sum = 0.0;
    for (const auto &[stage, ms] : report.timingsMs)
        if (stage != "wait")
            sum += ms;
    return sum;
}

constexpr std::chrono::milliseconds kGrabTimeout{500};
constexpr std::chrono::milliseconds kIdleWait{100};

} // namespace

Pipeline::Pipeline(QObject *parent)
    : QObject(parent)
    , m_clock(&systemClockUs)
{
    qRegisterMetaType<PipelineResult>();
    qRegisterMetaType<SourceStatus>();
    m_recorder.setStopListener([this](const std::string &message) {
        notify(Message::Kind::RecordingStopped, QString::fromStdString(message), m_generation);
    });
}

Pipeline::~Pipeline()
{
    stop();
    m_recorder.stop(); // its thread posts through members that go before it
    // The source outlives the members its listener posts through.
    const std::lock_guard lock(m_mutex);
    if (m_source)
        m_source->setStatusListener({});
}

std::expected<void, std::string> Pipeline::setSettings(const Settings &settings)
{
    if (auto valid = settings.matcher.validate(); !valid)
        return valid;
    if (auto valid = checkDownscale(settings.downscale); !valid)
        return valid;
    if (auto reachable = checkReachable(settings, 0); !reachable)
        return reachable;
    {
        const std::lock_guard lock(m_mutex);
        if (!(settings.matcher == m_settings.matcher) || settings.downscale != m_settings.downscale)
            m_settingsChanged = true; // the last frame is matched again
        if (!(settings.decisionParameters() == m_settings.decisionParameters()))
            m_decisionChanged = true;
        m_settings = settings;
    }
    m_frames.wake(); // the processing thread re-decides now, even with no new frame
    return {};
}

Settings Pipeline::settings() const
{
    const std::lock_guard lock(m_mutex);
    return m_settings;
}

void Pipeline::setCalibration(std::optional<StereoCalibration> calibration)
{
    const std::lock_guard lock(m_mutex);
    m_calibration = std::move(calibration);
    m_calibrationChanged = true;
}

void Pipeline::setSource(std::unique_ptr<FrameSource> source)
{
    const bool wasRunning = m_running.load();
    stopCapture();
    std::shared_ptr<FrameSource> shared(std::move(source));
    std::shared_ptr<FrameSource> old;
    std::uint64_t sourceGeneration = 0;
    {
        const std::lock_guard lock(m_mutex);
        old = std::exchange(m_source, shared);
        beginGeneration();
        sourceGeneration = ++m_sourceGeneration;
        m_sourceChanged = true;
        m_skippedFrames = shared ? shared->framesSkipped() : 0;
    }
    old.reset(); // outside the lock: a source may close itself (and report it) when destroyed
    if (shared) {
        shared->setStatusListener([this, sourceGeneration](const SourceStatus &status) { announceStatus(status, sourceGeneration); });
        // Opened before it came here (the window opens a source to check it), it reported its
        // state to no one: without this the old source's "closed" would be the last word.
        if (shared->isOpen())
            announceStatus(shared->status(), sourceGeneration);
    }
    if (m_frames.tryTake())
        --m_inFlight;
    if (wasRunning)
        startCapture();
}

void Pipeline::start()
{
    if (m_running.exchange(true))
        return;
    {
        const std::lock_guard lock(m_mutex);
        m_settingsChanged = true;
        m_calibrationChanged = true;
    }
    m_processThread = std::jthread([this](std::stop_token stop) { processLoop(stop); });
    startCapture();
}

void Pipeline::startCapture()
{
    m_captureThread = std::jthread([this](std::stop_token stop) { captureLoop(stop); });
}

void Pipeline::stopCapture()
{
    if (!m_captureThread.joinable())
        return;
    m_captureThread.request_stop();
    std::shared_ptr<FrameSource> source;
    {
        const std::lock_guard lock(m_mutex);
        source = m_source;
    }
    if (source)
        source->close(); // a grab waiting on the device returns now
    {
        // Through the mutex: a waiter between its check and its sleep cannot miss the stop.
        const std::lock_guard lock(m_pauseMutex);
    }
    m_pauseChanged.notify_all();
    m_captureThread.join();
}

void Pipeline::stop()
{
    if (!m_running.exchange(false))
        return;
    stopCapture();
    if (m_processThread.joinable()) {
        m_processThread.request_stop();
        m_frames.wake();
        m_processThread.join();
    }
    // Both threads are gone: whatever they left belongs to the run that ended.
    m_frames.clear();
    m_results.clear();
    m_inFlight = 0;
    const std::lock_guard lock(m_mutex);
    beginGeneration();
}

void Pipeline::beginGeneration()
{
    // With m_mutex held. The last frame and job are the old generation's: never re-decided or
    // re-matched into the new one.
    ++m_generation;
    m_lastFrame.reset();
    m_lastJob.reset();
}

void Pipeline::pause()
{
    // Under the lock the capture thread hands frames on with: see captureLoop.
    const std::lock_guard lock(m_pauseMutex);
    m_paused = true;
}

void Pipeline::resume()
{
    {
        const std::lock_guard lock(m_pauseMutex);
        m_paused = false;
        m_stepsRequested = 0;
    }
    m_pauseChanged.notify_all();
}

void Pipeline::step()
{
    {
        const std::lock_guard lock(m_pauseMutex);
        m_paused = true;
        ++m_stepsRequested;
    }
    m_pauseChanged.notify_all();
}

void Pipeline::captureLoop(std::stop_token stop)
{
    std::shared_ptr<FrameSource> source;
    std::uint64_t generation = 0;
    {
        const std::lock_guard lock(m_mutex);
        source = m_source;
        generation = m_generation;
    }
    if (!source)
        return;
    if (!source->isOpen()) {
        if (auto opened = source->open(); !opened) {
            notify(Message::Kind::Error, QString::fromStdString(opened.error()), generation);
            return;
        }
    }
    long long captured = 0;
    long long skipped = source->framesSkipped();
    m_skippedFrames = skipped;
    // Since the capture thread asked for the frame: kept across grabs that time out.
    std::optional<std::chrono::steady_clock::time_point> waitingSince;
    // What ends a wait in the pause (with m_pauseMutex held): play, a step, or the stop.
    const auto mayCapture = [&] { return stop.stop_requested() || !m_paused || m_stepsRequested > 0; };
    while (!stop.stop_requested()) {
        if (m_frameLimit >= 0 && captured >= m_frameLimit) {
            notify(Message::Kind::Ended, QStringLiteral("%1 frames captured").arg(captured), generation);
            break;
        }
        {
            std::unique_lock lock(m_pauseMutex);
            m_pauseChanged.wait(lock, mayCapture);
            if (stop.stop_requested())
                break;
        }
        if (m_delivery == Delivery::EveryFrame) {
            // Before the grab, not after: a frame taken now would wait behind the one in the
            // mailbox as well as the one in progress, and its capture time would say so.
            while (!stop.stop_requested() && !m_recorder.waitForRoom(kIdleWait)) {
            }
            while (!stop.stop_requested() && !m_frames.waitUntilEmpty(kIdleWait)) {
            }
            if (stop.stop_requested())
                break;
        }
        if (!waitingSince || m_paused)
            waitingSince = std::chrono::steady_clock::now(); // a pause is not the source's wait
        auto pair = source->grab(kGrabTimeout);
        if (!pair) {
            const GrabError &e = pair.error();
            if (stop.stop_requested())
                break;
            if (e.kind == GrabError::Kind::Timeout)
                continue;
            waitingSince.reset();
            if (e.kind == GrabError::Kind::EndOfStream) {
                notify(Message::Kind::Ended, QString::fromStdString(e.message), generation);
                break;
            }
            notify(Message::Kind::Error, QString::fromStdString(e.message), generation);
            if (!source->isOpen())
                break;
            continue; // one bad frame (a mismatched pair, a corrupt frame): the next may be fine
        }
        const double waitMs = millisecondsSince(*std::exchange(waitingSince, std::nullopt));
        {
            // Handed on (counted in flight) or held, decided under the lock pause() takes: a
            // pause either comes first, and the frame is held, or finds the frame in flight, so
            // that isIdle() never says idle while a frame is still to be shown.
            std::unique_lock lock(m_pauseMutex);
            if (m_paused) {
                // The pause came while this frame was being grabbed. A pause freezes the view at
                // once: a file's frame waits for play or a step; a camera's is dropped, since it
                // would be stale by then (a newer one comes).
                if (m_stepsRequested == 0 && source->isLive())
                    continue;
                m_pauseChanged.wait(lock, mayCapture);
                if (stop.stop_requested())
                    break;
                if (m_paused && m_stepsRequested > 0)
                    --m_stepsRequested;
            }
            ++m_inFlight;
        }
        ++captured;
        const long long skippedNow = source->framesSkipped();
        const long long skippedBefore = skippedNow - std::exchange(skipped, skippedNow);
        m_skippedFrames = skippedNow;
        m_recorder.record(*pair, skippedBefore); // queued or counted as left out; never waits
        std::shared_ptr<FrameSource> driven = source->robotDrive() ? source : nullptr;
        if (m_frames.put(Job{std::move(*pair), waitMs, generation, skippedNow, std::move(driven)}))
            --m_inFlight; // it took the place of a frame not yet processed, which is gone
    }
}

void Pipeline::processLoop(std::stop_token stop)
{
    FrameAnalyzer analyzer;
    while (!stop.stop_requested()) {
        std::optional<FrameResult> redecide;
        std::uint64_t generation = 0;
        DecisionParameters decision;
        {
            // Parameters are applied here, between frames, never in the middle of one.
            const std::lock_guard lock(m_mutex);
            if (m_settingsChanged || m_decisionChanged) {
                if (auto applied = analyzer.setSettings(m_settings); !applied)
                    qCWarning(lcPipeline) << "settings not applied:" << applied.error().c_str();
            }
            if (m_calibrationChanged)
                analyzer.setCalibration(m_calibration);
            if (m_sourceChanged) {
                analyzer.resetHealth();
                analyzer.setSourceMount(m_source ? m_source->cameraMount() : std::nullopt);
            }
            m_sourceChanged = false;
            if (m_decisionChanged && !m_settingsChanged)
                redecide = m_lastFrame;
            // Paused, a matcher change has no next frame to show in: match the last one again,
            // unless a frame (a stepped one) is waiting: it is newer and gets the new settings.
            if (m_settingsChanged && m_paused && m_lastJob && m_frames.putIfEmpty(*m_lastJob))
                ++m_inFlight;
            decision = m_settings.decisionParameters();
            generation = m_generation;
            m_settingsChanged = m_decisionChanged = m_calibrationChanged = false;
        }
        if (redecide) {
            PipelineResult result;
            result.frame = analyzer.decideAgain(*redecide, decision);
            result.decisionOnly = true;
            result.measurements.processed = m_processed.load();
            countInto(result.measurements);
            publish(std::move(result), generation);
        }

        auto job = m_frames.take(kIdleWait);
        if (!job || stop.stop_requested())
            continue;
        const std::int64_t startedUs = m_clock();
        {
            const std::lock_guard lock(m_mutex);
            if (job->generation == m_generation)
                m_lastJob = *job;
        }
        auto frame = analyzer.analyze(job->pair);
        // A frame that could not be analysed stops a driven robot: nothing is known.
        drive(*job, frame ? frame->report.decision.suggestion : Direction::Stop);
        if (!frame) {
            --m_inFlight;
            notify(Message::Kind::Error, QString::fromStdString(frame.error()), job->generation);
            continue;
        }
        PipelineResult result;
        PipelineMeasurements &m = result.measurements;
        m.waitMs = job->waitMs;
        m.stagesMs = stageSumMs(frame->report);
        m.processed = ++m_processed;
        countInto(m);
        m.skippedFrames = job->skipped; // as of this frame, not of the newest
        frame->report.timingsMs.insert(frame->report.timingsMs.begin(), {"wait", job->waitMs});
        result.frame = std::move(*frame);
        {
            const std::lock_guard lock(m_mutex);
            if (job->generation == m_generation)
                m_lastFrame = result.frame;
        }
        const std::int64_t processedUs = m_clock();
        m.queuedMs = millisecondsBetween(job->pair.timestampUs, startedUs);
        m.processingMs = millisecondsBetween(startedUs, processedUs);
        publish(std::move(result), job->generation, processedUs);
        --m_inFlight;
    }
}

void Pipeline::setDriveHold(StabilizerOptions hold)
{
    const std::lock_guard lock(m_mutex);
    m_driveHold = hold;
}

void Pipeline::drive(const Job &job, Direction suggestion)
{
    if (!job.source)
        return;
    RobotDrive *robot = job.source->robotDrive();
    if (!robot)
        return;
    DriveCommand command;
    command.sequence = job.pair.sequence;
    command.suggestion = suggestion;
    command.operatorStop = m_operatorStop;
    {
        const std::lock_guard lock(m_mutex);
        command.hold = m_driveHold;
    }
    robot->drive(command);
}

std::expected<void, std::string> Pipeline::startRecording(const QString &folder)
{
    std::shared_ptr<FrameSource> source;
    Settings settings;
    std::optional<StereoCalibration> calibration;
    {
        const std::lock_guard lock(m_mutex);
        source = m_source;
        settings = m_settings;
        calibration = m_calibration;
    }
    return m_recorder.start(folder, source ? source->description() : std::string("unknown"), settings, calibration);
}

long long Pipeline::stopRecording()
{
    const long long abandoned = m_recorder.stop();
    if (abandoned > 0)
        qCWarning(lcPipeline) << "recording stopped:" << abandoned << "queued frames abandoned, listed as missing";
    return abandoned;
}

bool Pipeline::isRecording() const
{
    return m_recorder.isRecording();
}

void Pipeline::countInto(PipelineMeasurements &measurements) const
{
    measurements.droppedFrames = m_frames.dropped();
    measurements.skippedFrames = m_skippedFrames.load();
    measurements.recording = m_recorder.isRecording();
    measurements.notRecorded = m_recorder.framesDropped();
}

bool Pipeline::isIdle() const
{
    return m_inFlight == 0 && !m_deliveryPending && !m_results.hasItem();
}

void Pipeline::post(Message message)
{
    // Every signal leaves from the owner's thread, whoever is listening and however connected;
    // one queue keeps them in the order they were posted.
    bool first = false;
    {
        const std::lock_guard lock(m_messagesMutex);
        first = m_messages.empty();
        m_messages.push_back(std::move(message));
    }
    if (first)
        QMetaObject::invokeMethod(this, &Pipeline::deliverMessages, Qt::QueuedConnection);
}

void Pipeline::notify(Message::Kind kind, const QString &text, std::uint64_t generation)
{
    post(Message{kind, text, {}, generation});
}

void Pipeline::announceStatus(const SourceStatus &status, std::uint64_t sourceGeneration)
{
    post(Message{Message::Kind::Status, {}, status, sourceGeneration});
}

void Pipeline::deliverMessages()
{
    std::vector<Message> messages;
    {
        const std::lock_guard lock(m_messagesMutex);
        messages.swap(m_messages);
    }
    // Checked one by one: a slot may call stop() or setSource(), which end a generation.
    for (const Message &m : messages) {
        switch (m.kind) {
        case Message::Kind::Status:
            if (m.generation == m_sourceGeneration)
                emit sourceStatusChanged(m.status);
            break;
        case Message::Kind::Ended:
            if (m.generation == m_generation)
                emit sourceEnded(m.text);
            break;
        case Message::Kind::Error:
            if (m.generation == m_generation)
                emit errorOccurred(m.text);
            break;
        case Message::Kind::RecordingStopped: // about the recording, whichever run it was
            emit recordingStopped(m.text);
            break;
        }
    }
}

void Pipeline::publish(PipelineResult result, std::uint64_t generation, std::int64_t processedUs)
{
    // Every frame when asked for; while paused too, so that a stepped frame's result is never
    // replaced (by its re-decision or re-match) before the owner has it.
    if (m_delivery == Delivery::EveryFrame || m_paused) {
        while (m_running && !m_results.waitUntilEmpty(kIdleWait)) {
        }
    }
    m_results.put(StampedResult{std::move(result), generation, processedUs});
    if (!m_deliveryPending.exchange(true))
        QMetaObject::invokeMethod(this, &Pipeline::deliver, Qt::QueuedConnection);
}

void Pipeline::deliver()
{
    m_deliveryPending = false;
    auto stamped = m_results.tryTake();
    if (!stamped || stamped->generation != m_generation)
        return; // nothing, or of a run that stopped or a source that was replaced
    PipelineMeasurements &m = stamped->result.measurements;
    m.droppedResults = m_results.dropped();
    if (!stamped->result.decisionOnly) {
        // Timed here, as it leaves: a busy owner's thread is part of the latency too.
        const std::int64_t deliveredUs = m_clock();
        m.deliveryMs = millisecondsBetween(stamped->processedUs, deliveredUs);
        m.latencyMs = millisecondsBetween(stamped->result.frame.captureTimestampUs, deliveredUs);
    }
    emit resultReady(stamped->result);
}

} // namespace stereoavoid
