// Recording raw pairs and playing them back, and what a failed write does.
#include "core/calibration/CalibrationReader.h"
#include "core/capture/ReplaySource.h"
#include "core/capture/SessionRecorder.h"
#include "core/capture/SourceFactory.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;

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
        QVERIFY(recorder.start(dir.path(), "test", Settings{}, std::nullopt));
        // The frames folder turns into a file: every image write now fails, as on a full disk.
        QVERIFY(QDir(dir.path()).rmdir(QStringLiteral("frames")));
        QFile blocker(dir.filePath(QStringLiteral("frames")));
        QVERIFY(blocker.open(QIODevice::WriteOnly));
        blocker.close();
        CapturedPair pair;
        pair.left = cv::Mat1b(8, 8, uchar(3));
        pair.right = pair.left;
        const auto result = recorder.record(pair);
        QVERIFY(!result);
        QVERIFY2(QString::fromStdString(result.error()).startsWith(QLatin1String("recording stopped: ")), result.error().c_str());
        QVERIFY(QString::fromStdString(result.error()).contains(QLatin1String("000000_left.png")));
        QVERIFY(!recorder.isRecording());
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
