// Playing a recording back: a replay opens only files inside its folder, and a line that cannot
// be a frame is said with the file and its line number after the frames before it have played.
#include "core/capture/ReplaySource.h"
#include "core/capture/SessionRecorder.h"
#include "core/capture/SourceFactory.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;

namespace {

const QString kSample = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2");

// The sample's first two pairs, recorded by the recorder into FOLDER (lines 1 and 2 of frames.jsonl).
bool recordTwoPairs(const QString &folder)
{
    SourceOptions options;
    options.framesPerSecond = 0.0;
    auto source = openSource("dir:" + kSample.toStdString(), options);
    if (!source)
        return false;
    SessionRecorder recorder;
    if (!recorder.start(folder, (*source)->description(), Settings{}, std::nullopt))
        return false;
    for (int i = 0; i < 2; ++i) {
        auto frame = (*source)->grab(std::chrono::milliseconds(1000));
        if (!frame || !recorder.record(*frame))
            return false;
    }
    recorder.stop();
    return recorder.framesRecorded() == 2;
}

bool appendLine(const QString &folder, const QByteArray &line)
{
    QFile frames(QDir(folder).filePath(QStringLiteral("frames.jsonl")));
    return frames.open(QIODevice::Append) && frames.write(line + '\n') == line.size() + 1;
}

} // namespace

class TestReplaySource : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;
    QString m_outsideLeft;  // a real image beside the recordings, never to be opened by a replay
    QString m_outsideRight;

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_outsideLeft = m_dir.filePath(QStringLiteral("outside_left.jpg"));
        m_outsideRight = m_dir.filePath(QStringLiteral("outside_right.jpg"));
        QVERIFY(QFile::copy(kSample + "/wall01_left.jpg", m_outsideLeft));
        QVERIFY(QFile::copy(kSample + "/wall01_right.jpg", m_outsideRight));
        m_outsideLeft = QFileInfo(m_outsideLeft).canonicalFilePath(); // as the message names it
    }

    void aBadLineEndsTheReplayAfterTheFramesBeforeIt_data()
    {
        QTest::addColumn<QString>("name");    // of the recording's folder
        QTest::addColumn<QByteArray>("line"); // the third line of frames.jsonl
        QTest::addColumn<QString>("link");    // made inside the folder first: "NAME>TARGET"
        QTest::addColumn<QString>("problem"); // after "DIR/frames.jsonl:3: "
        const QByteArray right = R"("right":"frames/000000_right.png")";
        QTest::newRow("a file in the folder above")
            << "above" << QByteArray(R"({"left":"../outside_left.jpg","right":"../outside_right.jpg"})") << QString()
            << R"("left" names ../outside_left.jpg, outside the recording)";
        QTest::newRow("a way out and back in that ends outside")
            << "around" << QByteArray(R"({"left":"frames/../../outside_left.jpg",)" + right + "}") << QString()
            << R"("left" names frames/../../outside_left.jpg, outside the recording)";
        QTest::newRow("an absolute path")
            << "absolute" << (R"({"left":")" + m_outsideLeft.toUtf8() + R"(",)" + right + "}") << QString()
            << R"("left" names )" + m_outsideLeft + ", outside the recording";
        QTest::newRow("the right image outside")
            << "right-outside" << QByteArray(R"({"left":"frames/000000_left.png","right":"../outside_right.jpg"})")
            << QString() << R"("right" names ../outside_right.jpg, outside the recording)";
        QTest::newRow("a symlink in the folder to a file outside")
            << "file-link" << QByteArray(R"({"left":"frames/link_left.jpg",)" + right + "}")
            << "frames/link_left.jpg>" + m_outsideLeft
            << R"("left" names frames/link_left.jpg, which leads outside the recording (to )" + m_outsideLeft + ")";
        QTest::newRow("a symlinked folder that leads outside")
            << "folder-link" << QByteArray(R"({"left":"frames/out/outside_left.jpg",)" + right + "}")
            << "frames/out>" + m_dir.path()
            << R"("left" names frames/out/outside_left.jpg, which leads outside the recording (to )" + m_outsideLeft + ")";
        QTest::newRow("left is a number, which named the folder itself")
            << "number" << QByteArray(R"({"left":5,)" + right + "}") << QString() << R"("left" is not a file name)";
        QTest::newRow("left is empty") << "empty" << QByteArray(R"({"left":"",)" + right + "}") << QString()
                                       << R"("left" is not a file name)";
        QTest::newRow("left without right") << "no-right" << QByteArray(R"({"left":"frames/000000_left.png"})")
                                            << QString() << R"("right" is not a file name)";
        QTest::newRow("a folder inside") << "a-folder" << QByteArray(R"({"left":"frames",)" + right + "}") << QString()
                                         << R"("left" names frames, which is not a file)";
        QTest::newRow("not JSON") << "not-json" << QByteArray(R"({"left":"frames/000000_left.png",)") << QString()
                                  << "not JSON (";
        QTest::newRow("an array") << "array" << QByteArray("[1,2]") << QString() << "not a JSON object";
        QTest::newRow("neither a frame nor a gap")
            << "neither" << QByteArray(R"({"sequence":7})") << QString()
            << R"(neither a frame ("left", "right") nor a gap ("missing"))";
    }

    void aBadLineEndsTheReplayAfterTheFramesBeforeIt()
    {
        QFETCH(QString, name);
        QFETCH(QByteArray, line);
        QFETCH(QString, link);
        QFETCH(QString, problem);
        const QString folder = m_dir.filePath(name);
        QVERIFY(recordTwoPairs(folder));
        if (!link.isEmpty()) {
            const QStringList parts = link.split(QLatin1Char('>'));
            QVERIFY(QFile::link(parts[1], QDir(folder).filePath(parts[0])));
        }
        QVERIFY(appendLine(folder, line));
        // A frame after the bad line is never played.
        QVERIFY(appendLine(folder, R"({"left":"frames/000001_left.png","right":"frames/000001_right.png"})"));

        for (const bool loop : {false, true}) {
            auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, loop});
            QVERIFY2(replay, replay ? "" : replay.error().c_str());
            QCOMPARE((*replay)->size(), std::size_t(2));
            QVERIFY((*replay)->open());
            for (const char *origin : {"/chair01_left.jpg", "/garden01_left.jpg"}) {
                auto frame = (*replay)->grab(std::chrono::milliseconds(1000));
                QVERIFY2(frame, frame ? "" : frame.error().message.c_str());
                QVERIFY2(frame->origin.ends_with(origin), frame->origin.c_str());
                QCOMPARE(frame->left.size(), cv::Size(640, 480));
            }
            auto failed = (*replay)->grab(std::chrono::milliseconds(1000));
            QVERIFY(!failed);
            QVERIFY(failed.error().kind == GrabError::Kind::Failed);
            const QString message = QString::fromStdString(failed.error().message);
            QVERIFY2(message.startsWith(folder + QStringLiteral("/frames.jsonl:3: ") + problem), qPrintable(message));
            auto end = (*replay)->grab(std::chrono::milliseconds(1000));
            QVERIFY(!end);
            QVERIFY(end.error().kind == GrabError::Kind::EndOfStream);
        }
    }

    // With no frame before it, the bad line is why the recording cannot be opened.
    void aBadFirstLineIsWhyItCannotBeOpened()
    {
        const QString folder = m_dir.filePath(QStringLiteral("first"));
        QVERIFY(recordTwoPairs(folder));
        QFile frames(QDir(folder).filePath(QStringLiteral("frames.jsonl")));
        QVERIFY(frames.open(QIODevice::WriteOnly | QIODevice::Truncate));
        frames.write(R"({"left":"../outside_left.jpg","right":"../outside_right.jpg"})" "\n");
        frames.close();
        auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, false});
        QVERIFY(!replay);
        QCOMPARE(QString::fromStdString(replay.error()),
                 folder + QStringLiteral(R"(/frames.jsonl:1: "left" names ../outside_left.jpg, outside the recording)"));
        // The same through the source factory, as --source replay:DIR opens it.
        auto opened = openSource("replay:" + folder.toStdString(), SourceOptions{});
        QVERIFY(!opened);
        QCOMPARE(QString::fromStdString(opened.error().message), QString::fromStdString(replay.error()));
    }

    // A symlink that stays inside the folder is a file of the recording like any other.
    void aSymlinkInsideTheFolderPlays()
    {
        const QString folder = m_dir.filePath(QStringLiteral("inner-link"));
        QVERIFY(recordTwoPairs(folder));
        QVERIFY(QFile::link(QStringLiteral("000000_left.png"), QDir(folder).filePath(QStringLiteral("frames/again_left.png"))));
        QVERIFY(appendLine(folder, R"({"left":"frames/again_left.png","right":"frames/000000_right.png","origin":"again"})"));
        auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, false});
        QVERIFY2(replay, replay ? "" : replay.error().c_str());
        QCOMPARE((*replay)->size(), std::size_t(3));
        QVERIFY((*replay)->open());
        cv::Mat first;
        for (int i = 0; i < 3; ++i) {
            auto frame = (*replay)->grab(std::chrono::milliseconds(1000));
            QVERIFY(frame);
            if (i == 0)
                first = frame->left;
            else if (i == 2)
                QCOMPARE(cv::norm(frame->left, first, cv::NORM_INF), 0.0);
        }
        QVERIFY((*replay)->grab(std::chrono::milliseconds(1000)).error().kind == GrabError::Kind::EndOfStream);
    }

    // session.json's calibration is a file of the recording too.
    void aCalibrationOutsideTheFolderIsRefused()
    {
        const QString folder = m_dir.filePath(QStringLiteral("calibration-outside"));
        QVERIFY(recordTwoPairs(folder));
        QFile session(QDir(folder).filePath(QStringLiteral("session.json")));
        QVERIFY(session.open(QIODevice::WriteOnly | QIODevice::Truncate));
        session.write(R"({"format":"stereoavoid-session","version":1,"calibration":")" STEREOAVOID_TEST_DATA
                      R"(/bumblebee2/stereo.yaml"})");
        session.close();
        auto replay = ReplaySource::fromFolder(folder.toStdString(), ReplaySource::Options{0.0, false});
        QVERIFY(!replay);
        QCOMPARE(QString::fromStdString(replay.error()),
                 folder + QStringLiteral("/session.json: \"calibration\" names " STEREOAVOID_TEST_DATA
                                         "/bumblebee2/stereo.yaml, outside the recording"));
    }
};

QTEST_MAIN(TestReplaySource)
#include "tst_replaysource.moc"
