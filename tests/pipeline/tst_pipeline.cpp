// The threaded pipeline: order, dropping stale frames, live parameters, control, bounded stop.
#include "core/pipeline/Pipeline.h"

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTest>

#include <opencv2/imgproc.hpp>

#include <condition_variable>
#include <mutex>
#include <thread>

using namespace stereoavoid;

namespace {

// Stands in for a camera: a textured plane at a known disparity, as fast as asked, for `count`
// frames (or without end), optionally blocking in grab() until closed.
class SyntheticSource : public FrameSource
{
public:
    SyntheticSource(std::string name, int count, cv::Size size = {320, 240}, bool blocking = false)
        : m_name(std::move(name)), m_count(count), m_blocking(blocking)
    {
        cv::Mat1b texture(size);
        cv::randu(texture, 0, 255);
        m_left = texture;
        m_right = cv::Mat1b(size, uchar(0));
        const int d = 20;
        texture.colRange(d, size.width).copyTo(m_right.colRange(0, size.width - d)); // right(x) = left(x + d)
    }

    std::string description() const override { return m_name; }
    int grabs() const { return m_grabs; }

protected:
    std::expected<void, std::string> openDevice() override
    {
        m_closed = false;
        m_served = 0;
        return {};
    }

    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds) override
    {
        ++m_grabs;
        if (m_blocking) {
            std::unique_lock lock(m_mutex);
            m_wake.wait(lock, [this] { return m_closed; }); // a device that never answers
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_name + ": closed"});
        }
        if (m_count >= 0 && m_served >= m_count)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_name + ": end"});
        CapturedPair pair;
        pair.left = m_left.clone();
        pair.right = m_right.clone();
        pair.origin = m_name + "#" + std::to_string(m_served++);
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
    int m_count;
    bool m_blocking;
    cv::Mat1b m_left, m_right;
    std::atomic<int> m_served{0};
    std::atomic<int> m_grabs{0};
    std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_closed = false;
};

Settings smallSearch()
{
    Settings s;
    s.matcher.range.numDisparities = 32;
    s.matcher.blockSize = 9;
    s.decision.threshold = 25.0; // reachable (below the largest disparity, 31) and above the scene's 20
    return s;
}

PipelineResult resultAt(const QSignalSpy &spy, qsizetype i) { return spy.at(i).at(0).value<PipelineResult>(); }

} // namespace

class TestPipeline : public QObject
{
    Q_OBJECT

private slots:
    void resultsArriveInOrder()
    {
        Pipeline pipeline;
        QVERIFY(pipeline.setSettings(smallSearch()));
        pipeline.setSource(std::make_unique<SyntheticSource>("A", 12));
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
            for (const char *stage : {"grab", "rectify", "match", "decide"}) {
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
        pipeline.setSource(std::make_unique<SyntheticSource>("fast", 60, cv::Size(1024, 768)));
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
        pipeline.setSource(std::make_unique<SyntheticSource>("endless", -1));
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
        pipeline.setSource(std::make_unique<SyntheticSource>("one", 1));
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
        auto source = std::make_unique<SyntheticSource>("stuck", -1, cv::Size(320, 240), true);
        SyntheticSource *raw = source.get();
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
        pipeline.setSource(std::make_unique<SyntheticSource>("A", -1));
        QSignalSpy results(&pipeline, &Pipeline::resultReady);
        pipeline.start();
        QTRY_VERIFY_WITH_TIMEOUT(results.count() >= 2, 10000);
        pipeline.setSource(std::make_unique<SyntheticSource>("B", -1));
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
        pipeline.setSource(std::make_unique<SyntheticSource>("steps", -1));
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
