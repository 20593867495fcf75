// The threaded pipeline: order, dropping stale frames, live parameters, control, bounded stop,
// nothing delivered of a stopped run or a replaced source, stepped frames kept, stage timings,
// recording beside capture, the camera's skipped frames, a frame's wait and latency on a clock the
// test sets.
#include "core/pipeline/Pipeline.h"

#include "core/capture/ReplaySource.h"

#include <QDeadlineTimer>
#include <QScopeGuard>
#include <QElapsedTimer>
#include <QDir>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgproc.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

using namespace stereoavoid;

namespace {

// The pipeline's clock, and a camera's, at the time the test sets (microseconds since the epoch).
class FakeClock
{
public:
    void setMs(std::int64_t ms) { m_us = ms * 1000; }
    std::function<std::int64_t()> function()
    {
        return [this] { return m_us.load(); };
    }

private:
    std::atomic<std::int64_t> m_us{0};
};

// A robot whose every drive() waits for the test's permit: the frame whose suggestion it carries
// stays in processing for as long as the test wants. Records the frames it was driven by.
class HeldRobot : public RobotDrive
{
public:
    void drive(const DriveCommand &command) override
    {
        std::unique_lock lock(m_mutex);
        m_driven.push_back(command.sequence);
        m_changed.wait(lock, [this] { return m_open || m_permits > 0; });
        if (!m_open)
            --m_permits;
    }
    void resetRobot() override {}
    void permit(int drives = 1)
    {
        {
            const std::lock_guard lock(m_mutex);
            m_permits += drives;
        }
        m_changed.notify_all();
    }
    // No more waiting: a test that ends (or fails) early never leaves the processing thread held.
    void open()
    {
        {
            const std::lock_guard lock(m_mutex);
            m_open = true;
        }
        m_changed.notify_all();
    }
    std::vector<long long> driven() const
    {
        const std::lock_guard lock(m_mutex);
        return m_driven;
    }

private:
    mutable std::mutex m_mutex;
    std::condition_variable m_changed;
    std::vector<long long> m_driven;
    int m_permits = 0;
    bool m_open = false;
};

// A textured plane at 20 px disparity: right(x) = left(x + 20).
std::pair<cv::Mat1b, cv::Mat1b> planeAt20(cv::Size size)
{
    cv::Mat1b texture(size);
    cv::randu(texture, 0, 255);
    cv::Mat1b right(size, uchar(0));
    const int d = 20;
    texture.colRange(d, size.width).copyTo(right.colRange(0, size.width - d));
    return {texture, right};
}

// Stands in for a camera that follows a script, one step per grab: a frame (after `pace`), a
// failed grab, the end, or a grab held until the test releases a frame or the source is closed.
// After the script, `then` repeats. Opening restarts the script and reports "streaming NAME".
class ScriptedSource : public FrameSource
{
public:
    enum class Step { Frame, Fail, End, Hold };

    ScriptedSource(std::string name, std::vector<Step> script, Step then, cv::Size size = {320, 240})
        : m_name(std::move(name)), m_script(std::move(script)), m_then(then)
    {
        std::tie(m_left, m_right) = planeAt20(size);
    }

    std::string description() const override { return m_name; }
    // As a camera that drains its ring: each frame served comes after `skips` it passed over.
    void setSkipsPerFrame(int skips) { m_skipsPerFrame = skips; }
    long long framesSkipped() const override
    {
        // Asked by the capture thread after each grab, on the way to handing the frame on.
        std::unique_lock lock(m_askMutex);
        if (m_holdAsk && m_grabs == m_holdAskAfterGrab) {
            m_askHeld = true;
            m_askWake.notify_all();
            m_askWake.wait(lock, [this] { return !m_holdAsk; });
            m_askHeld = false;
        }
        return m_skipped;
    }
    // Holds the capture thread when it asks framesSkipped() after grab `grab`, until let go.
    void holdAfterGrab(int grab)
    {
        const std::lock_guard lock(m_askMutex);
        m_holdAsk = true;
        m_holdAskAfterGrab = grab;
    }
    bool heldAfterGrab() const
    {
        const std::lock_guard lock(m_askMutex);
        return m_askHeld;
    }
    void letGo()
    {
        {
            const std::lock_guard lock(m_askMutex);
            m_holdAsk = false;
        }
        m_askWake.notify_all();
    }
    void setPace(std::chrono::milliseconds pace) { m_pace = pace; }
    void setLive(bool live) { m_live = live; }
    bool isLive() const override { return m_live; }
    // A held grab serves a frame.
    void release()
    {
        {
            const std::lock_guard lock(m_mutex);
            ++m_released;
        }
        m_wake.notify_all();
    }
    // Grabs begun: when grab k has begun, the capture thread has handed on every frame before it.
    int grabs() const { return m_grabs; }
    // Frames stamped with this clock, as a camera with its own does; else FrameSource stamps them.
    void setClock(std::function<std::int64_t()> clock) { m_clock = std::move(clock); }
    int stamped() const { return m_stamped; }
    // Closes the loop with this robot: each frame's suggestion drives it.
    void setRobot(std::shared_ptr<RobotDrive> robot) { m_robot = std::move(robot); }
    RobotDrive *robotDrive() override { return m_robot.get(); }

protected:
    std::expected<void, std::string> openDevice() override
    {
        {
            const std::lock_guard lock(m_mutex);
            m_closed = false;
        }
        m_position = 0;
        m_served = 0;
        reportStatus(SourceState::Streaming, m_name);
        return {};
    }

    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds) override
    {
        ++m_grabs;
        const Step step = m_position < m_script.size() ? m_script[m_position++] : m_then;
        std::unique_lock lock(m_mutex);
        switch (step) {
        case Step::End:
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_name + ": end"});
        case Step::Fail:
            return std::unexpected(GrabError{GrabError::Kind::Failed, m_name + ": a bad frame"});
        case Step::Hold:
            m_wake.wait(lock, [this] { return m_closed || m_released > 0; });
            if (m_closed)
                return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_name + ": closed"});
            --m_released;
            break;
        case Step::Frame:
            if (m_wake.wait_for(lock, m_pace, [this] { return m_closed; }))
                return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_name + ": closed"});
            break;
        }
        lock.unlock();
        CapturedPair pair;
        pair.left = m_left.clone();
        pair.right = m_right.clone();
        pair.origin = m_name + "#" + std::to_string(m_served++);
        m_skipped += m_skipsPerFrame;
        if (m_clock) {
            pair.timestampUs = m_clock();
            ++m_stamped;
        }
        return pair;
    }

    void closeDevice() override
    {
        {
            const std::lock_guard lock(m_mutex);
            m_closed = true;
        }
        m_wake.notify_all();
    }

private:
    std::string m_name;
    std::vector<Step> m_script;
    Step m_then;
    bool m_live = false;
    std::size_t m_position = 0; // the capture thread's alone
    int m_served = 0;
    std::chrono::milliseconds m_pace{0};
    cv::Mat1b m_left, m_right;
    std::atomic<int> m_grabs{0};
    int m_skipsPerFrame = 0;
    std::atomic<long long> m_skipped{0};
    std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_closed = false;
    int m_released = 0;
    std::function<std::int64_t()> m_clock;
    std::atomic<int> m_stamped{0};
    std::shared_ptr<RobotDrive> m_robot;
    mutable std::mutex m_askMutex;
    mutable std::condition_variable m_askWake;
    bool m_holdAsk = false;
    mutable bool m_askHeld = false;
    int m_holdAskAfterGrab = 0;
};

using Step = ScriptedSource::Step;

std::vector<Step> frames(int count) { return std::vector<Step>(std::size_t(count), Step::Frame); }

// Waits for the pipeline's threads without running this thread's event loop, so that what they
// queue for the owner stays queued. The limit only ends a test that would hang.
bool waitWithoutEvents(const std::function<bool()> &condition)
{
    const QDeadlineTimer limit(20000);
    while (!condition()) {
        if (limit.hasExpired())
            return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
}

QString sourceOf(const PipelineResult &result) { return QString::fromStdString(result.frame.report.source); }

double timing(const FrameReport &report, const std::string &stage)
{
    for (const auto &[name, ms] : report.timingsMs)
        if (name == stage)
            return ms;
    return -1.0;
}

Settings smallSearch()
{
    Settings s;
    s.matcher.range.numDisparities = 32;
    s.matcher.blockSize = 9;
    s.decision.threshold = 25.0; // reachable (below the largest disparity, 31) and above the scene's 20
    return s;
}

PipelineResult resultAt(const QSignalSpy &spy, qsizetype i) { return spy.at(i).at(0).value<PipelineResult>(); }

// A recorder's image writer held until the gate's promise is kept, or broken (a test that fails
// early): a disk as slow as the test wants, that never hangs it.
SessionRecorder::ImageWriter heldUntil(std::shared_future<void> gate)
{
    return [gate](const QString &path, const cv::Mat &image) {
        gate.wait();
        return SessionRecorder::pngWriter()(path, image);
    };
}

QByteArray recordedLines(const QString &folder)
{
    QFile file(QDir(folder).filePath(QStringLiteral("frames.jsonl")));
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

std::size_t replayedFrames(const QString &folder)
{
    auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, false});
    return replay ? (*replay)->size() : 0;
}

} // namespace

class TestPipeline : public QObject
{
    Q_OBJECT

private slots:
    void resultsArriveInOrder()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("A", frames(12), Step::End));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(!results.isEmpty() && resultAt(results, results.count() - 1).frame.report.frame == 11, 10000);
        long long previous = -1;
        for (qsizetype i = 0; i < results.count(); ++i) {
            const PipelineResult r = resultAt(results, i);
            QVERIFY(r.frame.report.frame > previous);
            previous = r.frame.report.frame;
            QVERIFY(!r.decisionOnly);
            QCOMPARE(r.frame.disparity.width(), 320);
            // The textured plane is at 20 px in the searched columns.
            const float d = r.frame.disparity.pixels(120, 200);
            QVERIFY2(std::abs(d - 20.0f) < 0.5f, qPrintable(QString::number(d)));
            for (const char *stage : {"wait", "rectify", "match", "decide"}) {
                bool found = false;
                for (const auto &[name, ms] : r.frame.report.timingsMs)
                    found = found || (name == stage && ms >= 0.0);
                QVERIFY2(found, stage);
            }
            QVERIFY(r.measurements.latencyMs >= 0.0);
        }
        pipeline.stop();
    }

    void aSlowMatcherDropsFramesAndShowsTheNewest()
    {
        Pipeline pipeline;
        Settings s; // 256 disparities at 1024x768: far slower than the source
        QVERIFY(pipeline.setSettings(s));
        pipeline.setSource(std::make_unique<ScriptedSource>("fast", frames(60), Step::End, cv::Size(1024, 768)));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(!results.isEmpty() && resultAt(results, results.count() - 1).frame.report.frame == 59, 20000);
        const PipelineResult last = resultAt(results, results.count() - 1);
        QVERIFY2(last.measurements.droppedFrames > 0, qPrintable(QString::number(last.measurements.droppedFrames)));
        QVERIFY(last.measurements.processed < 60);
        QCOMPARE(last.measurements.processed + last.measurements.droppedFrames, 60LL);
        pipeline.stop();
    }

    void aParameterChangeShowsInTheNextResult()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("endless", frames(0), Step::Frame));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 2, 10000);
        Settings changed = smallSearch();
        changed.decision.threshold = 15.0; // the plane at 20 px is now above T everywhere searched
        changed.matcher.uniquenessRatio = 5;
        QVERIFY(pipeline.setSettings(changed));
        const qsizetype before = results.count();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= before + 3, 10000);
        // Every result after the change carries it; none mixes old and new.
        bool seen = false;
        for (qsizetype i = before; i < results.count(); ++i) {
            const PipelineResult r = resultAt(results, i);
            if (r.frame.report.parameters.threshold == 15.0) {
                seen = true;
                QVERIFY(r.frame.report.decision.stats.windows[RightWindow].above > 0);
            } else {
                QVERIFY(!seen);
            }
        }
        QVERIFY(seen);
        pipeline.stop();
    }

    void aDecisionOnlyChangeReDecidesWithoutANewFrame()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("one", frames(1), Step::End));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1 && results.count() == 1, 10000);
        const PipelineResult first = resultAt(results, 0);
        QCOMPARE(first.frame.report.decision.decisions.multi == Direction::Forward, true);

        Settings s = smallSearch();
        s.decision.threshold = 10.0;
        s.decision.method = DecisionMethod::Mean;
        QVERIFY(pipeline.setSettings(s));
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 5000);
        const PipelineResult again = resultAt(results, 1);
        QVERIFY(again.decisionOnly);
        QCOMPARE(again.frame.report.frame, first.frame.report.frame); // the same frame
        QCOMPARE(again.frame.report.parameters.threshold, 10.0);
        QVERIFY(again.frame.report.decision.stats.windows[RightWindow].above > 0);
        QVERIFY(again.frame.report.decision.suggestion == again.frame.report.decision.decisions.mean);
        // The pair as captured comes along (the calibration wizard takes it), also when re-decided.
        QCOMPARE(first.frame.rawLeft.size(), cv::Size(320, 240));
        QCOMPARE(cv::norm(again.frame.rawLeft, first.frame.rawLeft, cv::NORM_INF), 0.0);
        QCOMPARE(cv::norm(again.frame.rawRight, first.frame.rawRight, cv::NORM_INF), 0.0);
        QVERIFY(cv::norm(first.frame.rawLeft, first.frame.rawRight, cv::NORM_INF) > 0.0);
        pipeline.stop();
    }

    void stopIsBoundedWhileTheSourceBlocks()
    {
        Pipeline pipeline;
        auto source = std::make_unique<ScriptedSource>("stuck", frames(0), Step::Hold);
        ScriptedSource *raw = source.get();
        pipeline.setSource(std::move(source));
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(raw->grabs() > 0, 5000); // the capture thread is inside grab()
        QElapsedTimer timer;
        timer.start();
        pipeline.stop();
        QVERIFY2(timer.elapsed() < 1000, qPrintable(QString::number(timer.elapsed())));
        QVERIFY(!pipeline.isRunning());
    }

    void switchingSourcesWhileRunning()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("A", frames(0), Step::Frame));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 2, 10000);
        pipeline.setSource(std::make_unique<ScriptedSource>("B", frames(0), Step::Frame));
        QTRY_VERIFY_WITH_TIMEOUT(QString::fromStdString(resultAt(results, results.count() - 1).frame.report.source)
                                     .startsWith(QLatin1String("B#")),
                                 10000);
        const qsizetype switched = results.count();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= switched + 2, 10000);
        for (qsizetype i = switched; i < results.count(); ++i)
            QVERIFY(QString::fromStdString(resultAt(results, i).frame.report.source).startsWith(QLatin1String("B#")));
        pipeline.stop();
    }

    void pauseAndStep()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("steps", frames(0), Step::Frame));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.pause();
        pipeline.start();
        QTest::qWait(300);
        QCOMPARE(results.count(), 0); // paused from the start: nothing is captured
        pipeline.step();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 5000);
        QTest::qWait(300);
        QCOMPARE(results.count(), 1); // exactly one frame per step
        pipeline.step();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 5000);
        QCOMPARE(resultAt(results, 1).frame.report.frame, resultAt(results, 0).frame.report.frame + 1);
        pipeline.resume();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 5, 10000);
        pipeline.stop();
    }

    // A pause that comes while a frame is being grabbed freezes the view at once: a file's frame
    // waits for the step, a camera's is dropped (stale by then) and the step takes the next.
    void aPauseDuringAGrabFreezesTheView_data()
    {
        QTest::addColumn<bool>("live");
        QTest::newRow("a file") << false;
        QTest::newRow("a camera") << true;
    }

    void aPauseDuringAGrabFreezesTheView()
    {
        QFETCH(bool, live);
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("held", std::vector<Step>{}, Step::Hold);
        ScriptedSource *held = source.get();
        held->setLive(live);
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        held->release();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(held->grabs() == 2, 5000); // the capture thread waits in the next grab
        pipeline.pause();
        held->release(); // that grab returns after the pause
        QTest::qWait(300);
        QCOMPARE(results.count(), 1);
        pipeline.step();
        if (live)
            held->release();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 5000);
        QCOMPARE(resultAt(results, 1).frame.report.source, std::string(live ? "held#2" : "held#1"));
        QTest::qWait(300);
        QCOMPARE(results.count(), 2); // one frame per step
        pipeline.stop();
    }

    // A frame the capture thread took before a pause is still on its way to the view: the
    // pipeline is not idle until it is shown, and nothing comes after it.
    void aFrameTakenBeforeAPauseIsInFlight()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("taken", std::vector<Step>{}, Step::Hold);
        ScriptedSource *taken = source.get();
        taken->holdAfterGrab(2);
        pipeline.setSource(std::move(source));
        const auto letGo = qScopeGuard([taken] { taken->letGo(); }); // a failed check must not leave it held
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        taken->release();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 5000);
        taken->release(); // the second frame, held after its grab
        QTRY_VERIFY_WITH_TIMEOUT(taken->heldAfterGrab(), 5000);
        pipeline.pause();
        QVERIFY(!pipeline.isIdle());
        taken->letGo();
        QTRY_VERIFY_WITH_TIMEOUT(pipeline.isIdle(), 5000);
        QTRY_COMPARE_WITH_TIMEOUT(results.count(), 2, 5000);
        QCOMPARE(resultAt(results, 1).frame.report.source, std::string("taken#1"));
        taken->release(); // a third frame grabbed while paused waits for play or a step
        QTest::qWait(300);
        QCOMPARE(results.count(), 2);
        QVERIFY(pipeline.isIdle());
        pipeline.stop();
    }

    void aStoppedRunDeliversNothingMore()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        // Every frame: processing waits for delivery, so results are left queued for the owner.
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
        auto source = std::make_unique<ScriptedSource>("run", frames(3), Step::Hold);
        ScriptedSource *raw = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        // The third grab begun: the second frame went to processing, so the first's result was made.
        QVERIFY(waitWithoutEvents([&] { return raw->grabs() >= 3; }));
        pipeline.stop();
        QCoreApplication::sendPostedEvents();
        QCOMPARE(results.count(), 0);

        pipeline.start(); // the same source, opened again: its script starts over
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 1, 10000);
        QCOMPARE(resultAt(results, 0).frame.report.frame, 0LL); // nothing of the first run came first
        pipeline.stop();
    }

    void aReplacedSourceDeliversNothingMore()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
        auto source = std::make_unique<ScriptedSource>("A", frames(3), Step::Hold);
        ScriptedSource *raw = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QVERIFY(waitWithoutEvents([&] { return raw->grabs() >= 3; })); // A's result waits for the owner
        pipeline.setSource(std::make_unique<ScriptedSource>("B", frames(0), Step::Frame));
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 2, 10000);
        for (qsizetype i = 0; i < results.count(); ++i)
            QVERIFY2(sourceOf(resultAt(results, i)).startsWith(QLatin1String("B#")), qPrintable(sourceOf(resultAt(results, i))));
        pipeline.stop();
    }

    void aDecisionChangeAfterASwitchLeavesTheOldMapAlone()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("A", frames(1), Step::Hold));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 10000);
        auto source = std::make_unique<ScriptedSource>("B", frames(0), Step::Hold);
        ScriptedSource *b = source.get();
        pipeline.setSource(std::move(source));
        Settings s = smallSearch();
        s.decision.threshold = 15.0;
        QVERIFY(pipeline.setSettings(s));
        QTest::qWait(300);
        QCOMPARE(results.count(), 1); // A's last map is not re-decided once B is the source
        b->release();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 10000);
        const PipelineResult r = resultAt(results, 1);
        QCOMPARE(sourceOf(r), QStringLiteral("B#0"));
        QVERIFY(!r.decisionOnly);
        QCOMPARE(r.frame.report.parameters.threshold, 15.0);
        pipeline.stop();
    }

    void anOldSourcesMessagesNeverFollowTheNewOnes()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("A", std::vector{Step::Frame, Step::Fail, Step::End}, Step::End);
        ScriptedSource *a = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy statuses(&pipeline, &Pipeline::sourceStatusChanged);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        QSignalSpy errors(&pipeline, &Pipeline::errorOccurred);
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        // A's error and end are queued (setSource joins A's capture thread) but not yet delivered.
        QVERIFY(waitWithoutEvents([&] { return a->grabs() >= 3; }));
        // Opened before it is handed over, as the operator window does: its "streaming" had no listener.
        auto b = std::make_unique<ScriptedSource>("B", frames(0), Step::Frame);
        QVERIFY(b->open());
        pipeline.setSource(std::move(b));
        QTRY_VERIFY_WITH_TIMEOUT(!results.isEmpty() && sourceOf(resultAt(results, results.count() - 1)).startsWith(QLatin1String("B#")),
                                 10000);
        QCoreApplication::sendPostedEvents();
        QCOMPARE(ended.count(), 0);
        QCOMPARE(errors.count(), 0);
        QVERIFY(!statuses.isEmpty());
        for (qsizetype i = 0; i < statuses.count(); ++i) {
            const auto status = statuses.at(i).at(0).value<SourceStatus>();
            QVERIFY2(status.state == SourceState::Streaming && status.message == "B",
                     qPrintable(QStringLiteral("%1 %2").arg(QLatin1String(toString(status.state).data()), QString::fromStdString(status.message))));
        }
        pipeline.stop();
    }

    void aSteppedFrameSurvivesAMatcherChange()
    {
        Pipeline pipeline;
        Settings s; // 256 disparities at 1024x768: matching takes long enough for the steps below to overtake it
        QVERIFY(pipeline.setSettings(s));
        auto source = std::make_unique<ScriptedSource>("steps", frames(0), Step::Frame, cv::Size(1024, 768));
        ScriptedSource *raw = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.pause();
        pipeline.start();
        pipeline.step();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 20000);
        s.matcher.uniquenessRatio = 5;
        QVERIFY(pipeline.setSettings(s)); // paused: frame 0 is matched again
        QVERIFY(waitWithoutEvents([&] { return !pipeline.isIdle(); })); // the re-match has begun
        pipeline.step();
        QVERIFY(waitWithoutEvents([&] { return raw->grabs() >= 2; })); // frame 1 waits while it runs
        s.matcher.uniquenessRatio = 25;
        QVERIFY(pipeline.setSettings(s)); // and another change comes before frame 1 is taken
        const auto steppedFrameShown = [&] {
            for (qsizetype i = 0; i < results.count(); ++i)
                if (resultAt(results, i).frame.report.frame == 1 && !resultAt(results, i).decisionOnly)
                    return true;
            return false;
        };
        QTRY_VERIFY_WITH_TIMEOUT(steppedFrameShown(), 20000);
        pipeline.stop();
    }

    void aSteppedFrameIsDeliveredBeforeItsReDecision()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<ScriptedSource>("steps", frames(0), Step::Frame));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.pause();
        pipeline.start();
        pipeline.step();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 10000);
        // The sleeps hold this thread's events back, so that frame 1's result and its re-decision
        // are both made before either is delivered; what is checked does not depend on them.
        pipeline.step();
        QTest::qSleep(300);
        Settings s = smallSearch();
        s.decision.threshold = 15.0;
        QVERIFY(pipeline.setSettings(s));
        QTest::qSleep(300);
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 3, 10000);
        QCOMPARE(resultAt(results, 1).frame.report.frame, 1LL);
        QVERIFY(!resultAt(results, 1).decisionOnly); // the link feeds on fresh results
        QVERIFY(resultAt(results, 2).decisionOnly);
        QCOMPARE(resultAt(results, 2).frame.report.parameters.threshold, 15.0);
        pipeline.stop();
    }

    void waitingForTheSourceIsTimedApartFromTheWork()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("paced", frames(2), Step::End);
        source->setPace(std::chrono::milliseconds(100)); // as a 10 fps file source
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 10000);
        for (qsizetype i = 0; i < results.count(); ++i) {
            const PipelineResult r = resultAt(results, i);
            const FrameReport &report = r.frame.report;
            QVERIFY2(timing(report, "wait") >= 100.0, qPrintable(QString::number(timing(report, "wait"))));
            QCOMPARE(r.measurements.waitMs, timing(report, "wait"));
            QCOMPARE(timing(report, "grab"), -1.0); // the old name, wait and work together, is gone
            for (const char *stage : {"rectify", "match", "decide"})
                QVERIFY2(timing(report, stage) >= 0.0, stage);
        }
        pipeline.stop();
    }

    void aFrameArrivingDuringProcessingWaitsForThatFrameAlone()
    {
        FakeClock clock;
        clock.setMs(10);
        auto robot = std::make_shared<HeldRobot>();
        Pipeline pipeline;
        const auto unhold = qScopeGuard([&] { robot->open(); }); // before the pipeline stops
        pipeline.setClock(clock.function());
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("camera", frames(0), Step::Hold);
        source->setClock(clock.function());
        source->setRobot(robot);
        ScriptedSource *camera = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        camera->release(); // frame 0 arrives at 10 ms and is taken at once
        QVERIFY(waitWithoutEvents([&] { return robot->driven().size() == 1; }));
        // Frames 1, 2 and 3 arrive at 20, 30 and 40 ms while frame 0 is in progress.
        for (int i = 1; i <= 3; ++i) {
            clock.setMs(10 + 10 * i);
            camera->release();
            QVERIFY(waitWithoutEvents([&] { return camera->grabs() >= i + 2; })); // frame i handed on
        }
        clock.setMs(45);
        robot->permit(); // frame 0 is done at 45 ms
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 1, 10000);
        QVERIFY(waitWithoutEvents([&] { return robot->driven().size() == 2; }));
        QVERIFY(robot->driven() == (std::vector<long long>{0, 3})); // the newest, never 1 or 2
        clock.setMs(60);
        robot->permit();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 2, 10000);

        const PipelineMeasurements first = resultAt(results, 0).measurements;
        QCOMPARE(first.queuedMs, 0.0);
        QCOMPARE(first.processingMs, 35.0);
        QCOMPARE(first.deliveryMs, 0.0);
        QCOMPARE(first.latencyMs, 35.0);

        const PipelineResult newest = resultAt(results, 1);
        const PipelineMeasurements &m = newest.measurements;
        QCOMPARE(newest.frame.report.frame, 3LL);
        QCOMPARE(m.droppedFrames, 2LL); // frames 1 and 2, replaced while they waited
        QCOMPARE(m.queuedMs, 5.0);      // from its arrival to frame 0's end: less than a frame interval
        QCOMPARE(m.processingMs, 15.0);
        QCOMPARE(m.latencyMs, 20.0);
        QCOMPARE(m.queuedMs + m.processingMs + m.deliveryMs, m.latencyMs);
        double stages = 0.0;
        for (const char *stage : {"rectify", "match", "fill", "decide"}) {
            QVERIFY2(timing(newest.frame.report, stage) >= 0.0, stage);
            stages += timing(newest.frame.report, stage);
        }
        QVERIFY(m.stagesMs > 0.0);
        QCOMPARE(m.stagesMs, stages); // the source's wait is not one of the frame's stages
    }

    void everyFrameAsksForAFrameOnlyWhenProcessingHasRoomForIt()
    {
        FakeClock clock;
        clock.setMs(10);
        auto robot = std::make_shared<HeldRobot>();
        Pipeline pipeline;
        const auto unhold = qScopeGuard([&] { robot->open(); });
        pipeline.setClock(clock.function());
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
        QVERIFY(pipeline.setSettings(smallSearch()));
        auto source = std::make_unique<ScriptedSource>("files", frames(0), Step::Frame);
        source->setClock(clock.function());
        source->setRobot(robot);
        ScriptedSource *files = source.get();
        pipeline.setSource(std::move(source));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        // Frame 0 in progress, frame 1 taken from the source at 10 ms to wait for it; no frame 2 yet.
        QVERIFY(waitWithoutEvents([&] { return robot->driven().size() == 1 && files->stamped() >= 2; }));
        clock.setMs(50);
        robot->permit(); // frame 0 done at 50 ms: frame 1 is taken, and only now frame 2 is read
        QVERIFY(waitWithoutEvents([&] { return robot->driven().size() == 2 && files->stamped() >= 3; }));
        clock.setMs(90);
        robot->permit(2);
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 3, 10000);
        for (qsizetype i = 0; i < 3; ++i)
            QCOMPARE(resultAt(results, i).frame.report.frame, static_cast<long long>(i));
        QCOMPARE(resultAt(results, 0).measurements.queuedMs, 0.0);
        QCOMPARE(resultAt(results, 1).measurements.queuedMs, 40.0); // behind frame 0 alone
        QCOMPARE(resultAt(results, 2).measurements.queuedMs, 40.0); // behind frame 1 alone
        QCOMPARE(resultAt(results, 2).measurements.droppedFrames, 0LL);
    }

    void aSlowRecordingNeverHoldsUpCapture()
    {
        QTemporaryDir dir;
        Pipeline pipeline;
        std::promise<void> gate; // shut until every frame is captured; after the pipeline, to go first
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setRecorderOptions(SessionRecorder::Options{2, std::chrono::milliseconds(20000), heldUntil(gate.get_future().share())});
        pipeline.setSource(std::make_unique<ScriptedSource>("A", frames(20), Step::End));
        QVERIFY(pipeline.startRecording(dir.path()));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(!results.isEmpty() && resultAt(results, results.count() - 1).frame.report.frame == 19, 10000);
        const PipelineMeasurements last = resultAt(results, results.count() - 1).measurements;
        QVERIFY(last.recording);
        // One frame held by the writer (or not yet taken), two queued: the rest left out.
        QVERIFY2(last.notRecorded == 17 || last.notRecorded == 18, qPrintable(QString::number(last.notRecorded)));
        gate.set_value();
        QCOMPARE(pipeline.stopRecording(), 0LL);
        QVERIFY(!pipeline.isRecording());
        QCOMPARE(replayedFrames(dir.path()), std::size_t(20 - last.notRecorded));
        QVERIFY(recordedLines(dir.path()).trimmed().split('\n').last().startsWith(R"({"missing":[)"));
        pipeline.stop();
    }

    void everyFrameDeliveryRecordsEveryFrame()
    {
        QTemporaryDir dir;
        Pipeline pipeline;
        std::promise<void> gate;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
        pipeline.setRecorderOptions(SessionRecorder::Options{1, std::chrono::milliseconds(20000), heldUntil(gate.get_future().share())});
        pipeline.setSource(std::make_unique<ScriptedSource>("A", frames(10), Step::End));
        QVERIFY(pipeline.startRecording(dir.path()));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        QSignalSpy ended(&pipeline, &Pipeline::sourceEnded);
        pipeline.start();
        // Capture goes on while the disk is shut, until the recorder's queue is full.
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 2, 10000);
        gate.set_value();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1 && results.count() == 10, 10000);
        QCOMPARE(resultAt(results, 9).measurements.notRecorded, 0LL);
        QCOMPARE(pipeline.stopRecording(), 0LL);
        QCOMPARE(replayedFrames(dir.path()), std::size_t(10));
        pipeline.stop();
    }

    void theCamerasSkippedFramesAreCountedAndRecorded()
    {
        QTemporaryDir dir;
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
        auto source = std::make_unique<ScriptedSource>("camera", frames(4), Step::End);
        source->setSkipsPerFrame(3);
        pipeline.setSource(std::move(source));
        QVERIFY(pipeline.startRecording(dir.path()));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() == 4, 10000);
        for (qsizetype i = 0; i < results.count(); ++i)
            QCOMPARE(resultAt(results, i).measurements.skippedFrames, 3LL * (i + 1));
        QCOMPARE(pipeline.stopRecording(), 0LL);
        // Before each frame's line, the frames the camera skipped.
        QCOMPARE(recordedLines(dir.path()).count(R"({"camera_skipped":3})"), 4);
        QCOMPARE(replayedFrames(dir.path()), std::size_t(4));
        pipeline.stop();
    }

    void aBadMatcherSettingIsRefused()
    {
        Pipeline pipeline;
        Settings s;
        s.matcher.blockSize = 3; // too small for block matching
        const auto result = pipeline.setSettings(s);
        QVERIFY(!result);
        QCOMPARE(pipeline.settings().matcher.blockSize, Settings{}.matcher.blockSize);
    }
};

int main(int argc, char **argv)
{
#if defined(__SANITIZE_THREAD__)
    // OpenCV's own thread pool (TBB) is not instrumented, so ThreadSanitizer cannot see it join:
    // under TSan, OpenCV's internal loops run serially and what is checked is our threading.
    cv::setNumThreads(0);
#endif
    QCoreApplication app(argc, argv);
    TestPipeline test;
    return QTest::qExec(&test, argc, argv);
}
#include "tst_pipeline.moc"
