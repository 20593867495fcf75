#include "core/pipeline/Pipeline.h"

#include "core/settings/SettingsCheck.h"

#include "core/base/Stopwatch.h"

#include <QLoggingCategory>
#include <QMetaObject>

#include <chrono>

// Filtered with QT_LOGGING_RULES or --log-rules ("stereoavoid.*.debug=true").
Q_LOGGING_CATEGORY(lcPipeline, "stereoavoid.pipeline", QtInfoMsg)

namespace stereoavoid {

namespace {

double millisecondsSinceEpochUs(std::int64_t timestampUs)
{
    const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
    return double(now - timestampUs) / 1000.0;
}

constexpr std::chrono::milliseconds kGrabTimeout{500};
constexpr std::chrono::milliseconds kIdleWait{100};

} // namespace

Pipeline::Pipeline(QObject *parent)
    : QObject(parent)
{
    qRegisterMetaType<PipelineResult>();
    qRegisterMetaType<SourceStatus>();
}

Pipeline::~Pipeline() { stop(); }

std::expected<void, std::string> Pipeline::setSettings(const Settings &settings)
{
    if (auto valid = settings.matcher.validate(); !valid)
        return valid;
    if (auto reachable = checkReachable(settings, 0); !reachable)
        return reachable;
    {
        const std::lock_guard lock(m_mutex);
        if (!(settings.matcher == m_settings.matcher))
            m_settingsChanged = true;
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
    if (shared) {
        shared->setStatusListener([this](const SourceStatus &status) { onOwnerThread([this, status] { emit sourceStatusChanged(status); }); });
    }
    {
        const std::lock_guard lock(m_mutex);
        m_source = std::move(shared);
        m_sourceChanged = true;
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
}

void Pipeline::pause()
{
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
    {
        const std::lock_guard lock(m_mutex);
        source = m_source;
    }
    if (!source)
        return;
    if (!source->isOpen()) {
        if (auto opened = source->open(); !opened) {
            notify(&Pipeline::errorOccurred, QString::fromStdString(opened.error()));
            return;
        }
    }
    long long captured = 0;
    while (!stop.stop_requested()) {
        if (m_frameLimit >= 0 && captured >= m_frameLimit) {
            notify(&Pipeline::sourceEnded, QStringLiteral("%1 frames captured").arg(captured));
            break;
        }
        {
            std::unique_lock lock(m_pauseMutex);
            m_pauseChanged.wait(lock, [&] { return stop.stop_requested() || !m_paused || m_stepsRequested > 0; });
            if (stop.stop_requested())
                break;
        }
        const auto start = std::chrono::steady_clock::now();
        auto pair = source->grab(kGrabTimeout);
        const double grabMs = millisecondsSince(start);
        if (!pair) {
            const GrabError &e = pair.error();
            if (stop.stop_requested())
                break;
            if (e.kind == GrabError::Kind::Timeout)
                continue;
            if (e.kind == GrabError::Kind::EndOfStream) {
                notify(&Pipeline::sourceEnded, QString::fromStdString(e.message));
                break;
            }
            notify(&Pipeline::errorOccurred, QString::fromStdString(e.message));
            if (!source->isOpen())
                break;
            continue; // one bad frame (a mismatched pair, a corrupt frame): the next may be fine
        }
        ++captured;
        if (m_paused) {
            const std::lock_guard lock(m_pauseMutex);
            if (m_stepsRequested > 0)
                --m_stepsRequested;
        }
        {
            const std::lock_guard lock(m_recorderMutex);
            if (m_recorder.isRecording()) {
                if (auto recorded = m_recorder.record(*pair); !recorded)
                    notify(&Pipeline::recordingStopped, QString::fromStdString(recorded.error()));
            }
        }
        if (m_delivery == Delivery::EveryFrame) {
            while (!stop.stop_requested() && !m_frames.waitUntilEmpty(kIdleWait)) {
            }
        }
        if (!m_frames.put(Job{std::move(*pair), grabMs}))
            ++m_inFlight;
    }
}

void Pipeline::processLoop(std::stop_token stop)
{
    FrameAnalyzer analyzer;
    while (!stop.stop_requested()) {
        bool redecide = false;
        bool rematch = false;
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
            if (m_sourceChanged)
                analyzer.resetHealth();
            m_sourceChanged = false;
            redecide = m_decisionChanged && !m_settingsChanged && m_lastFrame.has_value();
            // Paused, a matcher change has no next frame to show in: match the last one again.
            rematch = m_settingsChanged && m_paused && m_lastJob.has_value();
            if (rematch && !m_frames.put(*m_lastJob))
                ++m_inFlight;
            decision = m_settings.decisionParameters();
            m_settingsChanged = m_decisionChanged = m_calibrationChanged = false;
        }
        if (redecide) {
            PipelineResult result;
            {
                const std::lock_guard lock(m_mutex);
                result.frame = analyzer.decideAgain(*m_lastFrame, decision);
            }
            result.decisionOnly = true;
            result.measurements.processed = m_processed.load();
            result.measurements.droppedFrames = m_frames.dropped();
            publish(std::move(result));
        }

        auto job = m_frames.take(kIdleWait);
        if (!job || stop.stop_requested())
            continue;
        if (!rematch) {
            const std::lock_guard lock(m_mutex);
            m_lastJob = *job;
        }
        auto frame = analyzer.analyze(job->pair);
        if (!frame) {
            --m_inFlight;
            notify(&Pipeline::errorOccurred, QString::fromStdString(frame.error()));
            continue;
        }
        PipelineResult result;
        result.measurements.grabMs = job->grabMs;
        result.measurements.latencyMs = millisecondsSinceEpochUs(job->pair.timestampUs);
        result.measurements.processed = ++m_processed;
        result.measurements.droppedFrames = m_frames.dropped();
        frame->report.timingsMs.insert(frame->report.timingsMs.begin(), {"grab", job->grabMs});
        result.frame = std::move(*frame);
        {
            const std::lock_guard lock(m_mutex);
            m_lastFrame = result.frame;
        }
        publish(std::move(result));
        --m_inFlight;
    }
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
    const std::lock_guard lock(m_recorderMutex);
    return m_recorder.start(folder, source ? source->description() : std::string("unknown"), settings, calibration);
}

void Pipeline::stopRecording()
{
    const std::lock_guard lock(m_recorderMutex);
    m_recorder.stop();
}

bool Pipeline::isRecording() const
{
    const std::lock_guard lock(m_recorderMutex);
    return m_recorder.isRecording();
}

bool Pipeline::isIdle() const
{
    return m_inFlight == 0 && !m_deliveryPending && !m_results.hasItem();
}

template <typename F>
void Pipeline::onOwnerThread(F &&function)
{
    // Every signal leaves from the owner's thread, whoever is listening and however connected.
    QMetaObject::invokeMethod(this, std::forward<F>(function), Qt::QueuedConnection);
}

void Pipeline::notify(void (Pipeline::*signal)(const QString &), const QString &message)
{
    onOwnerThread([this, signal, message] { emit(this->*signal)(message); });
}

void Pipeline::publish(PipelineResult result)
{
    if (m_delivery == Delivery::EveryFrame) {
        while (m_running && !m_results.waitUntilEmpty(kIdleWait)) {
        }
    }
    m_results.put(std::move(result));
    if (!m_deliveryPending.exchange(true))
        QMetaObject::invokeMethod(this, &Pipeline::deliver, Qt::QueuedConnection);
}

void Pipeline::deliver()
{
    m_deliveryPending = false;
    auto result = m_results.tryTake();
    if (!result)
        return;
    result->measurements.droppedResults = m_results.dropped();
    emit resultReady(*result);
}

} // namespace stereoavoid
