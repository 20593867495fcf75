// Recording raw pairs and playing them back, what a failed write does, and the recorder's own
// thread: a slow disk never holds up capture, what it leaves out is counted and listed.
#include "core/calibration/CalibrationReader.h"
#include "core/capture/ReplaySource.h"
#include "core/capture/SessionRecorder.h"
#include "core/capture/SourceFactory.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

using namespace stereoavoid;

namespace {

// An image writer held shut until the test opens it: the disk as slow as the test wants.
class Gate
{
public:
    SessionRecorder::ImageWriter writer()
    {
        return [this](const QString &path, const cv::Mat &image) {
            {
                std::unique_lock lock(m_mutex);
                ++m_entered;
                m_changed.notify_all();
                m_changed.wait(lock, [this] { return m_open; });
            }
            return SessionRecorder::pngWriter()(path, image);
        };
    }
    void open()
    {
        const std::lock_guard lock(m_mutex);
        m_open = true;
        m_changed.notify_all();
    }
    // Writes begun (held or not).
    void waitUntilEntered(int writes)
    {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [&] { return m_entered >= writes; });
    }

private:
    std::mutex m_mutex;
    std::condition_variable m_changed;
    int m_entered = 0;
    bool m_open = false;
};

// Opens the gate however the test leaves, so that a failing test does not hang on it.
struct OpenOnExit {
    Gate &gate;
    ~OpenOnExit() { gate.open(); }
};

CapturedPair pairNumbered(long long sequence)
{
    CapturedPair pair;
    pair.left = cv::Mat1b(8, 8, uchar(sequence));
    pair.right = cv::Mat1b(8, 8, uchar(100 + sequence));
    pair.sequence = sequence;
    pair.timestampUs = 1'000'000 + 100'000 * sequence;
    pair.origin = "frame " + std::to_string(sequence);
    return pair;
}

// Only ends a test that would otherwise hang.
bool eventually(const std::function<bool()> &condition)
{
    for (int i = 0; i < 20000 && !condition(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return condition();
}

QList<QByteArray> linesOf(const QString &folder)
{
    QFile file(QDir(folder).filePath(QStringLiteral("frames.jsonl")));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    QList<QByteArray> lines = file.readAll().split('\n');
    lines.removeAll(QByteArray());
    return lines;
}

std::vector<std::string> replayedOrigins(const QString &folder)
{
    std::vector<std::string> origins;
    auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, false});
    if (!replay || !(*replay)->open())
        return origins;
    while (auto frame = (*replay)->grab(std::chrono::milliseconds(1000)))
        origins.push_back(frame->origin);
    return origins;
}

} // namespace

class TestSessionRecorder : public QObject
{
    Q_OBJECT

private slots:
    void recordThenReplay()
    {
        QTemporaryDir dir;
        const QString session = dir.filePath(QStringLiteral("run1"));
        SourceOptions options;
        options.framesPerSecond = 0.0;
        auto source = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", options);
        QVERIFY(source);
        auto calibration = readCalibration(STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml");
        QVERIFY(calibration);
        Settings settings;
        settings.decision.threshold = 95;

        SessionRecorder recorder;
        QVERIFY(recorder.start(session, (*source)->description(), settings, *calibration));
        std::vector<CapturedPair> recorded;
        while (auto frame = (*source)->grab(std::chrono::milliseconds(1000))) {
            frame->timestampUs = 1'000'000 + 100'000 * frame->sequence; // 10 fps
            QVERIFY(recorder.record(*frame));
            recorded.push_back(*frame);
        }
        recorder.stop();
        QCOMPARE(recorder.framesRecorded(), 5LL);

        auto replay = ReplaySource::fromFolder(session.toStdString(), ReplaySource::Options{0.0, false});
        QVERIFY2(replay, replay ? "" : replay.error().c_str());
        QCOMPARE((*replay)->size(), std::size_t(5));
        QVERIFY((*replay)->recordedSettings());
        QCOMPARE((*replay)->recordedSettings()->decision.threshold, 95.0);
        auto back = readCalibration((*replay)->calibrationFile());
        QVERIFY(back);
        QVERIFY((back->K1 - calibration->K1).norm() < 1e-9);
        QVERIFY((*replay)->open());
        for (const CapturedPair &original : recorded) {
            auto frame = (*replay)->grab(std::chrono::milliseconds(1000));
            QVERIFY(frame);
            QCOMPARE(cv::norm(frame->left, original.left, cv::NORM_INF), 0.0); // lossless
            QCOMPARE(cv::norm(frame->right, original.right, cv::NORM_INF), 0.0);
            QCOMPARE(frame->origin, original.origin);
        }
        QVERIFY(!(*replay)->grab(std::chrono::milliseconds(100)));
    }

    void recordedPace()
    {
        QTemporaryDir dir;
        SessionRecorder recorder;
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        for (int i = 0; i < 4; ++i) {
            CapturedPair pair;
            pair.left = cv::Mat1b(8, 8, uchar(i));
            pair.right = cv::Mat1b(8, 8, uchar(i));
            pair.sequence = i;
            pair.timestampUs = 5'000'000 + 150'000LL * i; // 150 ms apart
            QVERIFY(recorder.record(pair));
        }
        recorder.stop();
        auto replay = ReplaySource::fromFolder(dir.path().toStdString(), ReplaySource::Options{});
        QVERIFY(replay);
        QVERIFY((*replay)->open());
        QElapsedTimer timer;
        timer.start();
        for (int i = 0; i < 4; ++i)
            QVERIFY((*replay)->grab(std::chrono::milliseconds(1000)));
        QVERIFY2(timer.elapsed() >= 400, qPrintable(QString::number(timer.elapsed()))); // 3 gaps of 150 ms
    }

    void aTornLastLineIsSkipped()
    {
        QTemporaryDir dir;
        SessionRecorder recorder;
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        CapturedPair pair;
        pair.left = cv::Mat1b(8, 8, uchar(3));
        pair.right = pair.left;
        QVERIFY(recorder.record(pair));
        pair.sequence = 1;
        QVERIFY(recorder.record(pair));
        recorder.stop();
        // As if killed while writing a third frame: half a line, and an image of frame 1 gone.
        QFile frames(dir.filePath(QStringLiteral("frames.jsonl")));
        QVERIFY(frames.open(QIODevice::Append));
        frames.write("{\"sequence\":2,\"left\":\"frames/0000");
        frames.close();
        QVERIFY(QFile::remove(dir.filePath(QStringLiteral("frames/000001_right.png"))));
        auto replay = ReplaySource::fromFolder(dir.path().toStdString(), ReplaySource::Options{0.0, false});
        QVERIFY(replay);
        QCOMPARE((*replay)->size(), std::size_t(1));
    }

    void aFailedWriteStopsTheRecording()
    {
        QTemporaryDir dir;
        SessionRecorder recorder;
        std::mutex mutex;
        std::string stopped;
        recorder.setStopListener([&](const std::string &message) {
            const std::lock_guard lock(mutex);
            stopped = message;
        });
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        // The frames folder turns into a file: every image write now fails, as on a full disk.
        QVERIFY(QDir(dir.path()).rmdir(QStringLiteral("frames")));
        QFile blocker(dir.filePath(QStringLiteral("frames")));
        QVERIFY(blocker.open(QIODevice::WriteOnly));
        blocker.close();
        QVERIFY(recorder.record(pairNumbered(0))); // queued: the failure comes from the recorder's thread
        QVERIFY(eventually([&] { return !recorder.isRecording(); }));
        const std::lock_guard lock(mutex);
        QVERIFY2(QString::fromStdString(stopped).startsWith(QLatin1String("recording stopped: ")), stopped.c_str());
        QVERIFY(QString::fromStdString(stopped).contains(QLatin1String("000000_left.png")));
    }

    void aSlowDiskNeverHoldsUpCaptureAndTheGapIsListed()
    {
        QTemporaryDir dir;
        Gate gate;
        OpenOnExit opener{gate};
        SessionRecorder recorder(SessionRecorder::Options{2, std::chrono::milliseconds(3000), gate.writer()});
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        // Captured on another thread, so that a record() that waited for the shut gate fails
        // the test instead of hanging it.
        auto captured = std::async(std::launch::async, [&] {
            std::vector<bool> queued{recorder.record(pairNumbered(0))};
            gate.waitUntilEntered(1); // frame 0 is being written: the queue is empty again
            for (long long sequence = 1; sequence <= 4; ++sequence)
                queued.push_back(recorder.record(pairNumbered(sequence), sequence == 3 ? 1 : 0));
            return queued;
        });
        if (captured.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
            gate.open(); // or the capture thread would never end
            QFAIL("record() waited for the disk");
        }
        QCOMPARE(captured.get(), (std::vector<bool>{true, true, true, false, false})); // a queue of 2
        QCOMPARE(recorder.framesDropped(), 2LL);
        QCOMPARE(recorder.framesRecorded(), 0LL);

        gate.open();
        QVERIFY(eventually([&] { return recorder.framesRecorded() == 3; }));
        QVERIFY(recorder.record(pairNumbered(5), 2));
        QCOMPARE(recorder.stop(), 0LL);
        QCOMPARE(recorder.framesRecorded(), 4LL);
        QCOMPARE(recorder.framesDropped(), 2LL);

        const QList<QByteArray> lines = linesOf(dir.path());
        QCOMPARE(lines.size(), 5);
        QCOMPARE(lines.at(3), QByteArray(R"({"camera_skipped":3,"missing":[3,4]})"));
        QVERIFY(lines.at(4).contains(R"("sequence":5)"));
        QCOMPARE(replayedOrigins(dir.path()), (std::vector<std::string>{"frame 0", "frame 1", "frame 2", "frame 5"}));
    }

    void queuedFramesAreWrittenAtStop()
    {
        QTemporaryDir dir;
        Gate gate;
        OpenOnExit opener{gate};
        SessionRecorder recorder(SessionRecorder::Options{8, std::chrono::milliseconds(20000), gate.writer()});
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        QVERIFY(recorder.record(pairNumbered(0)));
        gate.waitUntilEntered(1);
        QVERIFY(recorder.record(pairNumbered(1)));
        QVERIFY(recorder.record(pairNumbered(2)));
        // Stopped while the disk still holds everything up; the gate opens once stop() has begun.
        auto stopped = std::async(std::launch::async, [&] { return recorder.stop(); });
        QVERIFY(eventually([&] { return !recorder.isRecording(); }));
        gate.open();
        QCOMPARE(stopped.get(), 0LL);
        QCOMPARE(recorder.framesRecorded(), 3LL);
        QCOMPARE(recorder.framesDropped(), 0LL);
        QCOMPARE(replayedOrigins(dir.path()), (std::vector<std::string>{"frame 0", "frame 1", "frame 2"}));
    }

    void stopAbandonsWhatItCannotWriteInTime()
    {
        QTemporaryDir dir;
        Gate gate;
        OpenOnExit opener{gate};
        SessionRecorder recorder(SessionRecorder::Options{8, std::chrono::milliseconds(0), gate.writer()});
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        QVERIFY(recorder.record(pairNumbered(0)));
        gate.waitUntilEntered(1);
        QVERIFY(recorder.record(pairNumbered(1)));
        QVERIFY(recorder.record(pairNumbered(2)));
        auto stopped = std::async(std::launch::async, [&] { return recorder.stop(); });
        QVERIFY(eventually([&] { return !recorder.isRecording(); }));
        gate.open(); // the frame being written is finished, the queued ones are not
        QCOMPARE(stopped.get(), 2LL);
        QCOMPARE(recorder.framesRecorded(), 1LL);
        QCOMPARE(recorder.framesDropped(), 2LL);
        const QList<QByteArray> lines = linesOf(dir.path());
        QCOMPARE(lines.size(), 2);
        QCOMPARE(lines.at(1), QByteArray(R"({"missing":[1,2]})"));
        QCOMPARE(replayedOrigins(dir.path()), (std::vector<std::string>{"frame 0"}));
    }

    void refusesToOverwriteARecording()
    {
        QTemporaryDir dir;
        SessionRecorder first;
        QVERIFY(first.start(dir.path(), "test", Settings{}, std::nullopt));
        first.stop();
        SessionRecorder second;
        const auto result = second.start(dir.path(), "test", Settings{}, std::nullopt);
        QVERIFY(!result);
        QVERIFY(QString::fromStdString(result.error()).contains(QLatin1String("already holds a recording")));
    }
};

QTEST_GUILESS_MAIN(TestSessionRecorder)
#include "tst_sessionrecorder.moc"
