// The stereo-avoid program as a user runs it: JSON output, exit codes and messages.
#include "tests/app/ProgramRun.h"
#include "ui/DirectionStyle.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QMap>
#include <QRegularExpression>
#include <QSet>
#include <QSettings>
#include <QUdpSocket>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>

namespace {

const QString kTeddy = QStringLiteral(STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png");
const QString kBumblebee = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/");

// A recording written by hand: session.json, `pairs` of the sample's pairs in frames/ named by
// frames.jsonl, then `moreLines`; with `calibration`, calibration.yaml holds it.
QString writeRecording(const QString &folder, int pairs, const QByteArray &moreLines, const QByteArray &calibration = {})
{
    QDir dir(folder);
    if (!dir.mkpath(QStringLiteral("frames")))
        return {};
    QByteArray session = R"({"format":"stereoavoid-session","version":1)";
    if (!calibration.isEmpty()) {
        QFile yaml(dir.filePath(QStringLiteral("calibration.yaml")));
        if (!yaml.open(QIODevice::WriteOnly) || yaml.write(calibration) != calibration.size())
            return {};
        session += R"(,"calibration":"calibration.yaml")";
    }
    QFile sessionFile(dir.filePath(QStringLiteral("session.json")));
    if (!sessionFile.open(QIODevice::WriteOnly) || sessionFile.write(session + "}\n") <= 0)
        return {};
    QByteArray lines;
    const QStringList scenes{"chair01", "garden01", "lantern01"};
    for (int i = 0; i < pairs; ++i) {
        for (const char *side : {"left", "right"}) {
            if (!QFile::copy(kBumblebee + scenes[i] + "_" + side + ".jpg", dir.filePath("frames/" + scenes[i] + "_" + side + ".jpg")))
                return {};
        }
        lines += QStringLiteral(R"({"sequence":%1,"left":"frames/%2_left.jpg","right":"frames/%2_right.jpg"})")
                     .arg(i)
                     .arg(scenes[i])
                     .toUtf8()
            + '\n';
    }
    QFile frames(dir.filePath(QStringLiteral("frames.jsonl")));
    if (!frames.open(QIODevice::WriteOnly) || frames.write(lines + moreLines) != lines.size() + moreLines.size())
        return {};
    return folder;
}

// The program's own lines on stderr, without what Qt's offscreen platform says about itself.
QStringList ourLines(const QByteArray &err)
{
    QStringList lines;
    for (const QString &line : QString::fromUtf8(err).split(QLatin1Char('\n'), Qt::SkipEmptyParts)) {
        if (line.startsWith(QLatin1String("stereo-avoid: ")))
            lines << line;
    }
    return lines;
}

} // namespace

class TestCli : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;

private:
    // The window, offscreen, with its own settings folder; its stderr gathers into err.
    void startWindow(QProcess &window, const QTemporaryDir &config, QByteArray &err, const QStringList &arguments)
    {
        QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
        environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        environment.insert(QStringLiteral("XDG_CONFIG_HOME"), config.path());
        window.setProcessEnvironment(environment);
        connect(&window, &QProcess::readyReadStandardError, this,
                [w = &window, e = &err] { *e += w->readAllStandardError(); });
        window.start(QStringLiteral(STEREOAVOID_EXECUTABLE), arguments);
    }

private slots:
    // Ground handling that cannot work is refused, naming what is missing (SPEC 4b).
    void groundNeedsAMountAndACalibration_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("says");
        const QStringList pair{"--headless", "--left", kBumblebee + "chair01_left.jpg", "--right",
                               kBumblebee + "chair01_right.jpg"};
        QTest::newRow("no height") << pair + QStringList{"--ground", "model", "--camera-pitch", "10", "--calibration",
                                                         kBumblebee + "stereo.yaml"}
                                   << "--camera-height";
        QTest::newRow("no pitch") << pair + QStringList{"--ground", "fit", "--camera-height", "0.5", "--calibration",
                                                        kBumblebee + "stereo.yaml"}
                                  << "--camera-pitch";
        QTest::newRow("no calibration") << pair + QStringList{"--ground", "model", "--camera-height", "0.5",
                                                              "--camera-pitch", "10"}
                                        << "--calibration";
        QTest::newRow("a map without calibration")
            << QStringList{"--headless", "--disparity", kTeddy, "--disparity-scale", "4", "--ground", "model",
                           "--camera-height", "0.5", "--camera-pitch", "10"}
            << "--calibration";
        QTest::newRow("a calibration for a map, without ground")
            << QStringList{"--headless", "--disparity", kTeddy, "--calibration", kBumblebee + "stereo.yaml"}
            << "--ground";
        QTest::newRow("a height out of range") << pair + QStringList{"--camera-height", "0"} << "--camera-height";
        QTest::newRow("a pitch out of range") << pair + QStringList{"--camera-pitch", "95"} << "--camera-pitch";
    }

    void groundNeedsAMountAndACalibration()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, says);
        const Run r = run(arguments);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(QString::fromUtf8(r.err).contains(says), r.err.constData());
        QVERIFY(r.out.isEmpty());
    }

    // A map given with --disparity and a calibration for its geometry: the floor of the mount is
    // labelled, and the line says which mount it used.
    void groundOnAGivenMap()
    {
        const Run r = run({"--headless", "--disparity", kTeddy, "--disparity-scale", "4", "--calibration",
                           kBumblebee + "stereo.yaml", "--ground", "model", "--camera-height", "0.5", "--camera-pitch",
                           "20"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        const QJsonObject g = o["ground"].toObject();
        QCOMPARE(g["mode"].toString(), QStringLiteral("model"));
        QCOMPARE(g["height_m"].toDouble(), 0.5);
        QCOMPARE(g["pitch_deg"].toDouble(), 20.0);
        QCOMPARE(g["fitted"].toBool(), false);
        for (const QJsonValue &w : o["windows"].toArray())
            QVERIFY(w.toObject().contains("floor"));
        // Without ground handling the line says so, and nothing is floor.
        const Run off = run({"--headless", "--disparity", kTeddy, "--disparity-scale", "4"});
        const QJsonObject offLine = QJsonDocument::fromJson(off.out).object();
        QCOMPARE(offLine["ground"].toObject()["mode"].toString(), QStringLiteral("off"));
        QVERIFY(offLine["ground"].toObject()["height_m"].isNull());
        QCOMPARE(offLine["windows"].toArray()[1].toObject()["floor"].toInt(), 0);
    }

    void teddyMatchesAPlainComputation()
    {
        const Run r = run({"--headless", "--disparity", kTeddy, "--disparity-scale", "4", "--threshold", "40"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.err.isEmpty());
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 1); // one JSON object per frame, one line each
        QJsonParseError error;
        const QJsonObject o = QJsonDocument::fromJson(lines[0], &error).object();
        QCOMPARE(error.error, QJsonParseError::NoError);
        QCOMPARE(o["width"].toInt(), 450);
        QCOMPARE(o["height"].toInt(), 375);
        QCOMPARE(o["threshold"].toDouble(), 40.0);
        QCOMPARE(o["method"].toString(), QStringLiteral("multi"));

        const cv::Mat stored = cv::imread(kTeddy.toStdString(), cv::IMREAD_UNCHANGED);
        const QJsonArray windows = o["windows"].toArray();
        QCOMPARE(windows.size(), 3);
        for (int k = 0; k < 3; ++k) {
            long long n = 0, v = 0, a = 0;
            double s = 0;
            for (int y = 0; y < stored.rows; ++y) {
                for (int x = k * stored.cols / 3; x < (k + 1) * stored.cols / 3; ++x, ++n) {
                    const int raw = stored.at<uchar>(y, x);
                    if (raw == 0)
                        continue;
                    ++v;
                    s += raw / 4.0;
                    a += raw / 4.0 > 40.0;
                }
            }
            const QJsonObject w = windows[k].toObject();
            QCOMPARE(w["pixels"].toInteger(), n);
            QCOMPARE(w["valid"].toInteger(), v);
            QCOMPARE(w["above"].toInteger(), a);
            const double mean = s / double(n);
            const double fraction = double(a) / double(n);
            QVERIFY2(std::abs(w["mean"].toDouble() - mean) <= 1e-6 * mean, qPrintable(QString::number(mean)));
            QVERIFY(std::abs(w["fraction"].toDouble() - fraction) <= 1e-6 * fraction);
        }
        // Left 4.0 %, center 3.3 %, right 10.7 % above 40 px: all below r, the center is clearest.
        QCOMPARE(o["decision"].toString(), QStringLiteral("forward"));
        QCOMPARE(o["decisions"].toObject()["mean"].toString(), QStringLiteral("forward"));
    }

    void bundledSampleWithoutSource()
    {
        // No source: the bundled Bumblebee2 scenes, looping, with their calibration.
        const Run r = run({"--headless", "--frames", "7", "--fps", "0", "--method", "mean", "--invalid", "exclude"});
        QCOMPARE(r.exitCode, 0);
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 7);
        for (int i = 0; i < lines.size(); ++i) {
            const QJsonObject o = QJsonDocument::fromJson(lines[i]).object();
            QCOMPARE(o["frame"].toInt(), i);
            QCOMPARE(o["width"].toInt(), 640);
            QCOMPARE(o["invalid"].toString(), QStringLiteral("exclude"));
            QVERIFY(o.contains("calibration"));
            QCOMPARE(o["decision"].toString(), o["decisions"].toObject()["mean"].toString());
        }
        // The sixth frame is the first scene again.
        QCOMPARE(QJsonDocument::fromJson(lines[5]).object()["source"].toString(),
                 QJsonDocument::fromJson(lines[0]).object()["source"].toString());
    }

    void everySourceKind_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<int>("frames");
        QTest::newRow("sample") << QStringList{"--source", "sample", "--frames", "2", "--fps", "0"} << 2;
        QTest::newRow("a pair") << QStringList{"--left", kBumblebee + "wall01_left.jpg", "--right", kBumblebee + "wall01_right.jpg"} << 1;
        QTest::newRow("a folder") << QStringList{"--source", "dir:" + kBumblebee, "--calibration", kBumblebee + "stereo.yaml"} << 5;
        QTest::newRow("a folder, looped") << QStringList{"--source", "dir:" + kBumblebee, "--loop", "--frames", "6"} << 6;
    }

    void everySourceKind()
    {
        QFETCH(QStringList, arguments);
        QFETCH(int, frames);
        const Run r = run(QStringList{"--headless"} + arguments);
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), frames);
        for (const QByteArray &line : lines)
            QVERIFY(QJsonDocument::fromJson(line).object().contains("decisions"));
    }

    void recordAndReplay()
    {
        const QString session = m_dir.filePath(QStringLiteral("session-a"));
        const Run recorded = run({"--headless", "--source", "sample", "--fps", "0", "--frames", "3", "--record", session});
        QVERIFY2(recorded.exitCode == 0, recorded.err.constData());
        const Run replayed = run({"--headless", "--source", "replay:" + session, "--fps", "0"});
        QVERIFY2(replayed.exitCode == 0, replayed.err.constData());
        const QList<QByteArray> a = recorded.out.trimmed().split('\n'), b = replayed.out.trimmed().split('\n');
        QCOMPARE(b.size(), 3);
        for (int i = 0; i < 3; ++i) {
            // Lossless: the same pixels give the same statistics; the calibration came along.
            const QJsonObject x = QJsonDocument::fromJson(a[i]).object(), y = QJsonDocument::fromJson(b[i]).object();
            QCOMPARE(y["windows"], x["windows"]);
            QCOMPARE(y["calibration"], x["calibration"]);
        }
    }

    void aKilledRecordingReplaysEveryCompletedFrame()
    {
        const QString session = m_dir.filePath(QStringLiteral("session-killed"));
        QProcess process;
        process.start(QStringLiteral(STEREOAVOID_EXECUTABLE),
                      {"--headless", "--source", "sample", "--fps", "10", "--record", session});
        QVERIFY(process.waitForStarted());
        // Wait for a few frames, then SIGKILL: no chance to clean up.
        QTRY_VERIFY_WITH_TIMEOUT(QDir(session + "/frames").entryList(QDir::Files).size() >= 8, 20000);
        process.kill();
        process.waitForFinished();

        const int pngs = int(QDir(session + "/frames").entryList({"*.png"}, QDir::Files).size());
        const Run replayed = run({"--headless", "--source", "replay:" + session, "--fps", "0"});
        QVERIFY2(replayed.exitCode == 0, replayed.err.constData());
        const int frames = int(replayed.out.trimmed().split('\n').size());
        // Every frame with both images on disk is replayed; at most the one being written is lost.
        QVERIFY2(frames >= pngs / 2 - 1 && frames >= 3, qPrintable(QStringLiteral("%1 frames, %2 images").arg(frames).arg(pngs)));
    }

    void noCameraOnTheBus()
    {
        const Run r = run({"--headless", "--source", "dc1394"});
        QCOMPARE(r.exitCode, 3);
        QVERIFY2(QString::fromUtf8(r.err).contains(QLatin1String("no camera found")), r.err.constData());
    }

    void band()
    {
        const Run r = run({"--headless", "--disparity", kTeddy, "--disparity-scale", "4", "--band", "0.5,1"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o["band"].toArray(), (QJsonArray{187, 375}));
        QCOMPARE(o["windows"].toArray()[0].toObject()["pixels"].toInt(), 150 * 188);
    }

    void rawBumblebeePairToDecision()
    {
        const QString rectified = m_dir.filePath(QStringLiteral("rectified"));
        const QString disparity = m_dir.filePath(QStringLiteral("chair-disparity.png"));
        const QString decisionMap = m_dir.filePath(QStringLiteral("chair-decision-map.png"));
        const Run r = run({"--headless", "--left", kBumblebee + "chair01_left.jpg", "--right", kBumblebee + "chair01_right.jpg",
                           "--calibration", kBumblebee + "stereo.yaml", "--save-disparity", disparity,
                           "--save-decision-map", decisionMap, "--save-rectified", rectified, "--matcher", "bm"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o["width"].toInt(), 640);
        QCOMPARE(o["blind_columns"].toInt(), 256); // 0 + 256 disparities: the whole left window
        const QJsonArray windows = o["windows"].toArray();
        QCOMPARE(windows[0].toObject()["blind"].toInt(), 480 * 213);
        QCOMPARE(windows[0].toObject()["valid"].toInt(), 0);
        QCOMPARE(windows[1].toObject()["blind"].toInt(), 480 * (256 - 213));
        const QJsonObject calibration = o["calibration"].toObject();
        QVERIFY(std::abs(calibration["baseline_m"].toDouble() - 0.120) < 0.002);
        // Rectified f is 494 px (alpha 0 crops the strong barrel distortion): T = 120 px is 0.494 m.
        QVERIFY(std::abs(calibration["threshold_m"].toDouble() - 0.494) < 0.005);
        for (const char *stage : {"rectify", "match", "decide"})
            QVERIFY2(o["timing_ms"].toObject().contains(QLatin1String(stage)), stage);

        QVERIFY(QFile::exists(rectified + "/000000_left.png"));
        QVERIFY(QFile::exists(rectified + "/000000_right.png"));
        // The map the decisions used reads back as the same statistics (a given map is not filled
        // again); the raw map holds only what the matcher matched.
        const Run again = run({"--headless", "--disparity", decisionMap, "--disparity-scale", "256"});
        QCOMPARE(again.exitCode, 0);
        const QJsonObject backObject = QJsonDocument::fromJson(again.out).object();
        QCOMPARE(backObject["fill"].toObject()["mode"].toString(), QStringLiteral("off"));
        const QJsonArray back = backObject["windows"].toArray();
        const Run raw = run({"--headless", "--disparity", disparity, "--disparity-scale", "256"});
        QCOMPARE(raw.exitCode, 0);
        const QJsonArray rawBack = QJsonDocument::fromJson(raw.out).object()["windows"].toArray();
        long long filled = 0;
        for (int k = 0; k < 3; ++k) {
            const QJsonObject w = windows[k].toObject();
            QCOMPARE(back[k].toObject()["valid"].toInt(), w["valid"].toInt());
            QVERIFY(std::abs(back[k].toObject()["mean"].toDouble() - w["mean"].toDouble()) < 0.01);
            QCOMPARE(rawBack[k].toObject()["valid"].toInt(), w["valid"].toInt() - w["filled"].toInt());
            QCOMPARE(rawBack[k].toObject()["known"].toDouble(), w["known"].toDouble());
            filled += w["filled"].toInt();
        }
        QVERIFY(filled > 0);
    }

    // SPEC 4a on the bundled sample (five raw Bumblebee2 scenes): the defaults never choose a
    // window that the camera did not see, and with StereoBM's blind left window nothing says left.
    void defaultsNeverChooseAnUnseenWindow_data()
    {
        QTest::addColumn<QStringList>("extra");
        QTest::addColumn<bool>("leftBlind");
        QTest::newRow("defaults (sad)") << QStringList{} << false;
        QTest::newRow("bm: the left window is blind") << QStringList{"--matcher", "bm"} << true;
    }

    void defaultsNeverChooseAnUnseenWindow()
    {
        QFETCH(QStringList, extra);
        QFETCH(bool, leftBlind);
        const Run r = run(QStringList{"--headless", "--source", "sample", "--frames", "5", "--fps", "0"} + extra);
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 5);
        const QStringList names{"left", "forward", "right"};
        for (const QByteArray &line : lines) {
            const QJsonObject o = QJsonDocument::fromJson(line).object();
            const QJsonArray windows = o["windows"].toArray();
            QCOMPARE(o["min_known"].toDouble(), 0.25);
            QCOMPARE(windows[0].toObject()["unknown"].toBool(), leftBlind);
            const QJsonObject decisions = o["decisions"].toObject();
            for (int k = 0; k < 3; ++k) {
                const QJsonObject w = windows[k].toObject();
                QCOMPARE(w["unknown"].toBool(), w["known"].toDouble() < 0.25);
                QCOMPARE(w["fraction"].toDouble(), w["above"].toDouble() / w["pixels"].toDouble()); // policy zero
                if (!w["unknown"].toBool())
                    continue;
                for (const char *method : {"mean", "threshold", "multi"})
                    QVERIFY2(decisions[QLatin1String(method)].toString() != names[k], line.constData());
            }
        }
    }

    // Swapped cameras give an almost empty map: never read as free. Every method stops (no
    // window is known) and, after a few frames in a row, the likely causes are named.
    void swappedCamerasAreNamed()
    {
        const QString swapped = m_dir.filePath(QStringLiteral("swapped"));
        QVERIFY(QDir().mkpath(swapped));
        QVERIFY(QFile::copy(kBumblebee + "chair01_right.jpg", swapped + "/chair01_left.jpg"));
        QVERIFY(QFile::copy(kBumblebee + "chair01_left.jpg", swapped + "/chair01_right.jpg"));
        const Run r = run({"--headless", "--source", "dir:" + swapped, "--loop", "--frames", "4", "--fps", "0",
                           "--calibration", kBumblebee + "stereo.yaml"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 4);
        for (int i = 0; i < 4; ++i) {
            const QJsonObject o = QJsonDocument::fromJson(lines[i]).object();
            QCOMPARE(o["decision"].toString(), QStringLiteral("stop"));
            const QJsonArray warnings = o["warnings"].toArray();
            QCOMPARE(warnings.size(), i < 2 ? 0 : 1);
            if (!warnings.isEmpty())
                QVERIFY2(warnings[0].toString().contains(QLatin1String("cameras swapped")), lines[i].constData());
        }
    }

    void thresholdInMetres()
    {
        const Run r = run({"--headless", "--left", kBumblebee + "wall01_left.jpg", "--right", kBumblebee + "wall01_right.jpg",
                           "--calibration", kBumblebee + "stereo.yaml", "--threshold", "1.0m"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        const QJsonObject calibration = o["calibration"].toObject();
        const double expected = calibration["focal_px"].toDouble() * calibration["baseline_m"].toDouble() / 1.0;
        QVERIFY(std::abs(o["threshold"].toDouble() - expected) < 1e-6 * expected);
        QVERIFY(std::abs(calibration["threshold_m"].toDouble() - 1.0) < 1e-9);
    }

    // SPEC 5: at --downscale 2 every pixel figure is at the processed resolution, and T and the
    // search range given by default follow the factor (120 px is 60 px; 256 disparities are 128).
    void downscaledRunReportsProcessedPixels()
    {
        const QStringList pair{"--headless", "--left", kBumblebee + "chair01_left.jpg", "--right",
                               kBumblebee + "chair01_right.jpg", "--calibration", kBumblebee + "stereo.yaml"};
        const Run full = run(pair);
        const Run half = run(pair + QStringList{"--downscale", "2"});
        QVERIFY2(full.exitCode == 0, full.err.constData());
        QVERIFY2(half.exitCode == 0, half.err.constData());
        const QJsonObject f = QJsonDocument::fromJson(full.out).object();
        const QJsonObject h = QJsonDocument::fromJson(half.out).object();
        QCOMPARE(f["downscale"].toInt(), 1);
        QCOMPARE(h["downscale"].toInt(), 2);
        QCOMPARE(h["width"].toInt(), 320);
        QCOMPARE(h["height"].toInt(), 240);
        QCOMPARE(h["threshold"].toDouble(), 60.0);
        QCOMPARE(h["windows"].toArray()[1].toObject()["pixels"].toInt(), 107 * 240);
        // The calibration at the processed size: half the focal length, the same distance for T.
        const QJsonObject fc = f["calibration"].toObject(), hc = h["calibration"].toObject();
        QVERIFY(std::abs(hc["focal_px"].toDouble() - fc["focal_px"].toDouble() / 2.0) < 1e-9 * fc["focal_px"].toDouble());
        QVERIFY(std::abs(hc["threshold_m"].toDouble() - fc["threshold_m"].toDouble()) < 1e-6);

        // T given with the factor is taken as it is, in processed pixels; in metres it stays metres.
        const Run given = run(pair + QStringList{"--downscale", "2", "--threshold", "50"});
        QCOMPARE(QJsonDocument::fromJson(given.out).object()["threshold"].toDouble(), 50.0);
        const Run metres = run(pair + QStringList{"--downscale", "2", "--threshold", "1.0m"});
        QVERIFY2(metres.exitCode == 0, metres.err.constData());
        const QJsonObject m = QJsonDocument::fromJson(metres.out).object()["calibration"].toObject();
        QVERIFY(std::abs(m["threshold_m"].toDouble() - 1.0) < 1e-9);
    }

    void reportsEqualTheHeadlessJson()
    {
        const QString jsonl = m_dir.filePath(QStringLiteral("run.jsonl"));
        const QString csv = m_dir.filePath(QStringLiteral("run.csv"));
        const QStringList common{"--headless", "--source", "dir:" + kBumblebee, "--calibration", kBumblebee + "stereo.yaml"};
        const Run a = run(common + QStringList{"--report", jsonl});
        const Run b = run(common + QStringList{"--report", csv});
        QVERIFY2(a.exitCode == 0 && b.exitCode == 0, a.err.constData());
        QFile j(jsonl), c(csv);
        QVERIFY(j.open(QIODevice::ReadOnly) && c.open(QIODevice::ReadOnly));
        QCOMPARE(j.readAll(), a.out); // the same objects, line for line
        const QList<QByteArray> stdoutLines = b.out.trimmed().split('\n');
        const QList<QByteArray> rows = c.readAll().trimmed().split('\n');
        QCOMPARE(rows.size(), stdoutLines.size() + 1); // a header, then one row per frame
        const QList<QByteArray> header = rows[0].split(',');
        for (int i = 0; i < stdoutLines.size(); ++i) {
            const QJsonObject o = QJsonDocument::fromJson(stdoutLines[i]).object();
            const QList<QByteArray> row = rows[i + 1].split(',');
            QCOMPARE(row.size(), header.size());
            const auto cell = [&](const char *name) { return QString::fromUtf8(row[header.indexOf(name)]); };
            QCOMPARE(cell("frame").toInt(), o["frame"].toInt());
            QCOMPARE(cell("decision"), o["decision"].toString());
            QCOMPARE(cell("decision_mean"), o["decisions"].toObject()["mean"].toString());
            const QJsonArray w = o["windows"].toArray();
            QCOMPARE(cell("center_valid").toLongLong(), w[1].toObject()["valid"].toInteger());
            QCOMPARE(cell("right_above").toLongLong(), w[2].toObject()["above"].toInteger());
            QVERIFY(std::abs(cell("right_mean").toDouble() - w[2].toObject()["mean"].toDouble()) < 1e-6);
            QVERIFY(std::abs(cell("center_fraction").toDouble() - w[1].toObject()["fraction"].toDouble()) < 1e-9);
        }
    }

    void offscreenScreenshots()
    {
        const QString dir = m_dir.filePath(QStringLiteral("shots"));
        QProcess process;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        env.remove(QStringLiteral("DISPLAY"));
        process.setProcessEnvironment(env);
        process.start(QStringLiteral(STEREOAVOID_EXECUTABLE), {"--screenshot", dir, "--frames", "3"});
        QVERIFY(process.waitForFinished(60000));
        QCOMPARE(process.exitCode(), 0);
        const QStringList shots = QDir(dir).entryList({"*.png"}, QDir::Files, QDir::Name);
        QCOMPARE(shots, (QStringList{"000000_chair01_left.png", "000001_garden01_left.png", "000002_lantern01_left.png"}));
        for (const QString &name : shots) {
            const QImage image(QDir(dir).filePath(name));
            QCOMPARE(image.size(), QSize(1280, 800)); // the window's size
            // Not blank: many colours (images, the colour bar, overlays), and a direction's colour.
            QSet<QRgb> colours;
            bool suggestionColour = false;
            for (int y = 0; y < image.height(); y += 4) {
                for (int x = 0; x < image.width(); x += 4) {
                    const QColor c = image.pixelColor(x, y);
                    colours.insert(c.rgb());
                    for (stereoavoid::Direction d : {stereoavoid::Direction::Forward, stereoavoid::Direction::Left,
                                                     stereoavoid::Direction::Right, stereoavoid::Direction::Rotate})
                        suggestionColour = suggestionColour || c == stereoavoid::directionColor(d);
                }
            }
            QVERIFY2(colours.size() > 500, qPrintable(QString::number(colours.size())));
            QVERIFY(suggestionColour);
        }
    }

    // SPEC 5: --window-size and --screenshot-view; the teleoperation view is dark, with the
    // suggestion's arrow in its colour.
    void screenshotsAtASizeOfEitherView_data()
    {
        QTest::addColumn<QString>("view");
        QTest::addColumn<QSize>("size");
        QTest::newRow("main") << "main" << QSize(1024, 640);
        QTest::newRow("teleop") << "teleop" << QSize(1024, 576);
    }

    void screenshotsAtASizeOfEitherView()
    {
        QFETCH(QString, view);
        QFETCH(QSize, size);
        const QString dir = m_dir.filePath(QStringLiteral("shots-") + view);
        const QString sizeText = QStringLiteral("%1x%2").arg(size.width()).arg(size.height());
        const Run r = run({"--screenshot", dir, "--frames", "1", "--window-size", sizeText, "--screenshot-view", view},
                          {{"QT_QPA_PLATFORM", "offscreen"}});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QImage image(QDir(dir).filePath(QStringLiteral("000000_chair01_left.png")));
        QCOMPARE(image.size(), size);
        int dark = 0, total = 0, inDirectionColour = 0;
        for (int y = 0; y < image.height(); y += 2) {
            for (int x = 0; x < image.width(); x += 2) {
                const QColor c = image.pixelColor(x, y);
                ++total;
                dark += c.lightness() < 30;
                for (stereoavoid::Direction d : {stereoavoid::Direction::Forward, stereoavoid::Direction::Left,
                                                 stereoavoid::Direction::Right, stereoavoid::Direction::Rotate})
                    inDirectionColour += c == stereoavoid::directionColor(d);
            }
        }
        QVERIFY2(inDirectionColour > 20, qPrintable(QString::number(inDirectionColour)));
        // The teleoperation view's black surround, which the operator window does not have.
        if (view == QLatin1String("teleop"))
            QVERIFY2(dark > total / 5, qPrintable(QStringLiteral("%1 of %2").arg(dark).arg(total)));
        else
            QVERIFY2(dark < total / 5, qPrintable(QStringLiteral("%1 of %2").arg(dark).arg(total)));
    }

    void sweepOverThreeSettings()
    {
        const QString base = m_dir.filePath(QStringLiteral("t-sweep.csv"));
        const QStringList folder{"--source", "dir:" + kBumblebee, "--calibration", kBumblebee + "stereo.yaml"};
        const Run sweep = run(folder + QStringList{"--sweep", "threshold=30:50:10", "--invalid", "exclude", "--report", base});
        QVERIFY2(sweep.exitCode == 0, sweep.err.constData());
        const QList<QByteArray> summary = sweep.out.trimmed().split('\n');
        QCOMPARE(summary.size(), 3);
        for (int i = 0; i < 3; ++i) {
            const int t = 30 + 10 * i;
            // The same as three separate runs at each T.
            const Run single = run(QStringList{"--headless"} + folder
                                   + QStringList{"--threshold", QString::number(t), "--invalid", "exclude"});
            QVERIFY(single.exitCode == 0);
            QMap<QString, int> expected;
            for (const QByteArray &line : single.out.trimmed().split('\n'))
                ++expected[QJsonDocument::fromJson(line).object()["decision"].toString()];
            const QJsonObject row = QJsonDocument::fromJson(summary[i]).object();
            QCOMPARE(row["setting"].toString(), QStringLiteral("threshold=%1").arg(t));
            QCOMPARE(row["frames"].toInt(), 5);
            for (const char *d : {"forward", "left", "right", "rotate", "stop"})
                QCOMPARE(row[QLatin1String(d)].toInt(), expected.value(QLatin1String(d)));
        }
        QFile rows(m_dir.filePath(QStringLiteral("t-sweep.csv")));
        QVERIFY(rows.open(QIODevice::ReadOnly));
        QCOMPARE(rows.readAll().trimmed().split('\n').size(), 1 + 3 * 5); // a row per setting and frame
        QVERIFY(QFile::exists(m_dir.filePath(QStringLiteral("t-sweep-summary.csv"))));
        const QImage plot(m_dir.filePath(QStringLiteral("t-sweep-summary.png")));
        QVERIFY(!plot.isNull() && plot.width() >= 800);
    }

    // min-known is sweepable: at 0 (the paper) StereoBM's blind left window reads as free and
    // "mean" goes left on every frame; from 0.25 on, never.
    void sweepOverTheKnownShare()
    {
        const QString base = m_dir.filePath(QStringLiteral("q-sweep.csv"));
        const Run sweep = run({"--source", "sample", "--fps", "0", "--frames", "5", "--matcher", "bm", "--method", "mean",
                               "--sweep", "min-known=0:0.5:0.25", "--report", base});
        QVERIFY2(sweep.exitCode == 0, sweep.err.constData());
        const QList<QByteArray> summary = sweep.out.trimmed().split('\n');
        QCOMPARE(summary.size(), 3);
        QCOMPARE(QJsonDocument::fromJson(summary[0]).object()["setting"].toString(), QStringLiteral("min-known=0"));
        QCOMPARE(QJsonDocument::fromJson(summary[0]).object()["left"].toInt(), 5);
        for (int i = 1; i < 3; ++i)
            QCOMPARE(QJsonDocument::fromJson(summary[i]).object()["left"].toInt(), 0);
    }

    // A profile's unreachable T is refused naming the profile and its key; the command line's
    // own value on top of it is named as the option.
    void profileWithAnUnreachableThreshold()
    {
        const QString profile = m_dir.filePath(QStringLiteral("far.json"));
        {
            QFile f(profile);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"format":"stereoavoid-settings","version":1,"name":"far","parameters":{"threshold":300}})");
        }
        const Run r = run({"--headless", "--source", "sample", "--profile", profile});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("profile " + profile.toUtf8() + ", key \"threshold\": T = 300 px can never be exceeded"),
                 r.err.constData());
        const Run fixed = run({"--headless", "--source", "sample", "--frames", "1", "--fps", "0", "--profile", profile,
                               "--threshold", "120"});
        QVERIFY2(fixed.exitCode == 0, fixed.err.constData());
    }

    void calibrateThenUse()
    {
        const QString output = m_dir.filePath(QStringLiteral("bb2.yaml"));
        const QString ros = m_dir.filePath(QStringLiteral("bb2-ros"));
        const Run r = run({"--calibrate", QStringLiteral(STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard"), "--board", "6x4",
                           "--square", "0.030", "--output", output, "--ros-output", ros});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QString text = QString::fromUtf8(r.out);
        QVERIFY(text.contains(QLatin1String("pairs used: 11 of 11")));
        const QRegularExpression baseline(QStringLiteral("baseline: ([0-9.]+) m"));
        const auto m = baseline.match(text);
        QVERIFY(m.hasMatch());
        QVERIFY(std::abs(m.captured(1).toDouble() - 0.120) < 0.0024); // within 2 %
        QVERIFY(text.contains(QLatin1String("before rectification")));
        // The written calibration (and its ROS twin) rectify the raw scenes.
        for (const QString &calibration : {output, ros}) {
            const Run used = run({"--headless", "--left", kBumblebee + "chair01_left.jpg", "--right",
                                  kBumblebee + "chair01_right.jpg", "--calibration", calibration});
            QVERIFY2(used.exitCode == 0, used.err.constData());
            const QJsonObject o = QJsonDocument::fromJson(used.out).object();
            QVERIFY(std::abs(o["calibration"].toObject()["baseline_m"].toDouble() - 0.120) < 0.0024);
            QVERIFY(o["windows"].toArray()[2].toObject()["valid"].toInt() > 30000);
        }
    }

    void calibrateErrors_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<int>("exitCode");
        QTest::addColumn<QString>("message");
        const QString chess = QStringLiteral(STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard");
        const QString out = QStringLiteral("/tmp/never-written.yaml");
        QTest::newRow("a board size that matches nothing")
            << QStringList{"--calibrate", chess, "--board", "7x7", "--square", "0.03", "--output", out} << 3 << "7x7";
        QTest::newRow("a folder without pairs") << QStringList{"--calibrate", "/no/folder", "--board", "6x4", "--square",
                                                               "0.03", "--output", out}
                                                << 3 << "/no/folder";
        QTest::newRow("no board size") << QStringList{"--calibrate", chess, "--square", "0.03", "--output", out} << 2
                                       << "--calibrate needs --board";
        QTest::newRow("a board size that is not one") << QStringList{"--calibrate", chess, "--board", "six", "--square",
                                                                     "0.03", "--output", out}
                                                      << 2 << "--board: 'six'";
    }

    void calibrateErrors()
    {
        QFETCH(QStringList, arguments);
        QFETCH(int, exitCode);
        QFETCH(QString, message);
        const Run r = run(arguments);
        QCOMPARE(r.exitCode, exitCode);
        QVERIFY2(QString::fromUtf8(r.err).contains(message), r.err.constData());
    }

    void suggestionDatagramsAndTheWatchdog()
    {
        QUdpSocket receiver;
        QVERIFY(receiver.bind(QHostAddress::LocalHost, 0));
        const QString target = QStringLiteral("127.0.0.1:%1").arg(receiver.localPort());
        // One frame a second with a 300 ms watchdog: frame, stop, frame.
        QProcess process;
        process.start(QStringLiteral(STEREOAVOID_EXECUTABLE),
                      {"--headless", "--source", "sample", "--frames", "2", "--fps", "1", "--udp", target, "--stale-ms",
                       "300", "--hold-frames", "1"});
        QVERIFY(process.waitForFinished(30000));
        QCOMPARE(process.exitCode(), 0);
        QList<QJsonObject> received;
        while (receiver.hasPendingDatagrams()) {
            QByteArray datagram(int(receiver.pendingDatagramSize()), '\0');
            receiver.readDatagram(datagram.data(), datagram.size());
            QJsonParseError error;
            received << QJsonDocument::fromJson(datagram, &error).object();
            QCOMPARE(error.error, QJsonParseError::NoError);
        }
        // frame 0, stop at 300 ms and again every 100 ms until frame 1, then the stream's last stop.
        QVERIFY2(received.size() >= 5, qPrintable(QString::number(received.size())));
        for (qsizetype i = 0; i < received.size(); ++i)
            QCOMPARE(received[i]["datagram"].toInteger(), i + 1);
        // A slow start (a sanitizer build) has the watchdog stop before the first frame: fail safe.
        qsizetype frame0 = 0;
        while (frame0 < received.size() && received[frame0]["sequence"].toInt() == -1) {
            QCOMPARE(received[frame0]["suggestion"].toString(), QStringLiteral("stop"));
            ++frame0;
        }
        QVERIFY2(received.size() >= frame0 + 5, qPrintable(QString::number(received.size())));
        QCOMPARE(received[frame0]["sequence"].toInt(), 0);
        QVERIFY(received[frame0]["windows"].toArray().size() == 3);
        QVERIFY(received[frame0].contains("raw") && received[frame0].contains("latency_ms"));
        QVERIFY(received[frame0]["sent_ms"].toInteger() > 0);
        qsizetype frame1 = -1;
        for (qsizetype i = frame0 + 1; i < received.size(); ++i) {
            if (received[i]["suggestion"].toString() != QLatin1String("stop")) {
                frame1 = i;
                break;
            }
            QVERIFY(received[i]["reason"].toString().contains(QLatin1String("no fresh result")));
            QCOMPARE(received[i]["sequence"].toInt(), 0);
        }
        QVERIFY2(frame1 >= frame0 + 3, "stop is sent again while the results are stale"); // >= 2 stops in the 700 ms gap
        QCOMPARE(received[frame1]["sequence"].toInt(), 1); // it recovers by itself
        QCOMPARE(received.last()["suggestion"].toString(), QStringLiteral("stop"));
        QCOMPARE(received.last()["reason"].toString(), QStringLiteral("stream closed"));
    }

    // Issue 16: the window honours the command line. Order: defaults, the last run's settings,
    // the profile, the options; --record, --report, --save-disparity, --save-rectified and
    // --swap-left-right do in the window what they do headless.
    void theWindowHonoursTheCommandLine()
    {
        QTemporaryDir config;
        {
            // The last run: T 90 px, the mean method, rate 0.5, unknown pixels excluded.
            QSettings last(config.filePath(QStringLiteral("StereoAvoid/stereo-avoid.conf")), QSettings::IniFormat);
            last.setValue(QStringLiteral("session/settings"),
                          QStringLiteral(R"({"format":"stereoavoid-settings","version":1,"parameters":)"
                                         R"({"threshold":90,"method":"mean","rate":0.5,"invalid":"exclude"}})"));
        }
        const QString profile = m_dir.filePath(QStringLiteral("gui-profile.json"));
        {
            QFile f(profile);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"format":"stereoavoid-settings","version":1,"parameters":{"threshold":60,"method":"threshold"}})");
        }
        const QString report = m_dir.filePath(QStringLiteral("gui-report.jsonl"));
        const QString session = m_dir.filePath(QStringLiteral("gui-session"));
        const QString rectified = m_dir.filePath(QStringLiteral("gui-rectified"));
        const QString disparity = m_dir.filePath(QStringLiteral("gui-disparity.png"));
        QProcess gui;
        QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
        environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        environment.insert(QStringLiteral("XDG_CONFIG_HOME"), config.path());
        gui.setProcessEnvironment(environment);
        gui.start(QStringLiteral(STEREOAVOID_EXECUTABLE),
                  {"--source", "sample", "--fps", "0", "--frames", "3", "--swap-left-right", "--profile", profile,
                   "--rate", "0.3", "--report", report, "--record", session, "--save-rectified", rectified,
                   "--save-disparity", disparity});
        const auto lines = [](const QString &path) {
            QFile f(path);
            return f.open(QIODevice::ReadOnly) ? f.readAll().count('\n') : 0;
        };
        QTRY_COMPARE_WITH_TIMEOUT(lines(report), 3, 30000);
        QTRY_COMPARE_WITH_TIMEOUT(lines(session + QStringLiteral("/frames.jsonl")), 3, 10000);
        QCOMPARE(gui.state(), QProcess::Running); // the window stays open after the last frame
        gui.kill(); // the report and the recording are whole at any moment
        gui.waitForFinished();

        QFile rows(report);
        QVERIFY(rows.open(QIODevice::ReadOnly));
        QJsonObject row;
        for (const QByteArray &line : rows.readAll().split('\n')) {
            if (line.isEmpty())
                continue;
            row = QJsonDocument::fromJson(line).object();
            QCOMPARE(row["threshold"].toDouble(), 60.0);             // the profile over the last run
            QCOMPARE(row["method"].toString(), QStringLiteral("threshold"));
            QCOMPARE(row["rate"].toDouble(), 0.3);                   // the command line over both
            QCOMPARE(row["invalid"].toString(), QStringLiteral("exclude")); // the last run's, left alone
        }
        // Swapped cameras match almost nothing: the third frame says so.
        QVERIFY2(row["warnings"].toArray().first().toString().contains(QLatin1String("swapped")),
                 QJsonDocument(row).toJson().constData());
        QVERIFY(QFile::exists(rectified + QStringLiteral("/000000_left.png")));
        QVERIFY(QFile::exists(rectified + QStringLiteral("/000002_right.png")));
        QVERIFY(QFile::exists(m_dir.filePath(QStringLiteral("gui-disparity_000001.png"))));
        const Run replayed = run({"--headless", "--source", "replay:" + session, "--fps", "0"});
        QCOMPARE(replayed.exitCode, 0);
        QCOMPARE(replayed.out.count('\n'), 3); // every frame from the first
    }

    // What the command line names and cannot work ends every mode the same way, before a window
    // opens: headless's exit code and its one line on stderr, word for word.
    void everyModeEndsAsHeadlessDoes_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<int>("exitCode");
        QTest::addColumn<QString>("message"); // the start of the line after "stereo-avoid: "
        const QString outside = m_dir.filePath(QStringLiteral("outside-left.jpg"));
        QFile::copy(kBumblebee + "wall01_left.jpg", outside);
        const QString brokenCalibration = writeRecording(m_dir.filePath(QStringLiteral("replay-broken-calibration")), 2, {},
                                                         "garbage: [\n");
        const QString outsideOnly = writeRecording(m_dir.filePath(QStringLiteral("replay-outside")), 0,
                                                   R"({"left":"../outside-left.jpg","right":"../outside-left.jpg"})" "\n");
        const QString plainFile = m_dir.filePath(QStringLiteral("plain-file"));
        std::ofstream(plainFile.toStdString()) << "not a folder\n";

        QTest::newRow("an unknown kind of source") << QStringList{"--source", "foo:bar"} << 2
                                                   << "--source: 'foo:bar' is not a source; allowed:";
        QTest::newRow("a course swapped") << QStringList{"--source", "sim:corridor", "--swap-left-right"} << 2
                                          << "--swap-left-right: sim:corridor renders its pair the right way round";
        QTest::newRow("a stream to a host that is not there")
            << QStringList{"--frames", "1", "--udp", "nosuch.invalid:5600"} << 2 << "--udp: cannot resolve 'nosuch.invalid'";
        QTest::newRow("a calibration that is not one")
            << QStringList{"--calibration", kBumblebee + "notes.txt"} << 3
            << kBumblebee + "notes.txt: cannot be parsed as YAML or XML (line 3";
        QTest::newRow("a replay with a broken calibration")
            << QStringList{"--source", "replay:" + brokenCalibration} << 3
            << brokenCalibration + "/calibration.yaml: line 1: a [ or { is never closed";
        QTest::newRow("a replay of a file outside it")
            << QStringList{"--source", "replay:" + outsideOnly} << 3
            << outsideOnly + R"(/frames.jsonl:1: "left" names ../outside-left.jpg, outside the recording)";
        QTest::newRow("a missing folder") << QStringList{"--source", "dir:/no/such/folder"} << 3 << "/no/such/folder";
        QTest::newRow("a recording into a file") << QStringList{"--record", plainFile} << 3
                                                 << plainFile + ": cannot create the recording folder";
        QTest::newRow("saved maps into a missing folder")
            << QStringList{"--save-disparity", "/no/such/folder/d.png"} << 3
            << "/no/such/folder/d.png: cannot be written (there is no folder /no/such/folder)";
    }

    void everyModeEndsAsHeadlessDoes()
    {
        QFETCH(QStringList, arguments);
        QFETCH(int, exitCode);
        QFETCH(QString, message);
        QTemporaryDir config; // the window's last run's settings: none
        const QList<QPair<QString, QString>> environment{{"QT_QPA_PLATFORM", "offscreen"}, {"XDG_CONFIG_HOME", config.path()}};
        const Run headless = run(QStringList{"--headless"} + arguments, environment);
        QCOMPARE(headless.exitCode, exitCode);
        QVERIFY2(headless.err.startsWith("stereo-avoid: " + message.toUtf8()), headless.err.constData());
        QCOMPARE(headless.err.count('\n'), 1);
        const QString shots = m_dir.filePath(QStringLiteral("never-shot"));
        for (const QStringList &mode : {QStringList{"--screenshot", shots}, QStringList{}}) {
            const Run r = run(mode + arguments, environment);
            const QByteArray what = (mode.isEmpty() ? "the window: " : "screenshots: ") + r.err;
            QVERIFY2(r.exitCode == exitCode, qPrintable(what + " exit " + QByteArray::number(r.exitCode)));
            QVERIFY2(r.err == headless.err, what.constData()); // word for word, one line
            QVERIFY(r.out.isEmpty());
        }
        QVERIFY(QDir(shots).isEmpty());
    }

    // A recording whose third line leads outside it: the two frames before it play in every
    // mode, then the line is named; headless and screenshot runs end with exit 3, the window says it
    // on stderr and in the window and stays open.
    void aBadReplayLineAfterGoodFrames()
    {
        const QString folder = writeRecording(m_dir.filePath(QStringLiteral("replay-bad-third")), 2,
                                              R"({"left":"/etc/passwd","right":"frames/chair01_right.jpg"})" "\n");
        QVERIFY(!folder.isEmpty());
        const QString line = QStringLiteral("stereo-avoid: ") + folder
            + R"(/frames.jsonl:3: "left" names /etc/passwd, outside the recording)";
        const QStringList replay{"--source", "replay:" + folder, "--fps", "0"};
        for (int attempt = 0; attempt < 2; ++attempt) { // the last frame before the error is never lost
            const Run headless = run(QStringList{"--headless"} + replay);
            QCOMPARE(headless.exitCode, 3);
            const QList<QByteArray> lines = headless.out.trimmed().split('\n');
            QCOMPARE(lines.size(), 2);
            QVERIFY(QJsonDocument::fromJson(lines[1]).object()["source"].toString().endsWith(QLatin1String("garden01_left.jpg")));
            QCOMPARE(QString::fromUtf8(headless.err), line + '\n');
        }
        const QString shots = m_dir.filePath(QStringLiteral("bad-third-shots"));
        const Run screenshots = run(QStringList{"--screenshot", shots} + replay, {{"QT_QPA_PLATFORM", "offscreen"}});
        QCOMPARE(screenshots.exitCode, 3);
        QCOMPARE(QDir(shots).entryList({"*.png"}, QDir::Files).size(), 2);
        QCOMPARE(ourLines(screenshots.err), QStringList{line});

        QTemporaryDir config;
        QProcess window;
        QByteArray err;
        startWindow(window, config, err, replay);
        QTRY_VERIFY_WITH_TIMEOUT(ourLines(err).contains(line), 20000);
        QCOMPARE(window.state(), QProcess::Running);
        window.kill();
        window.waitForFinished();
        QCOMPARE(ourLines(err), QStringList{line});
    }

    // A map that cannot be written at the first frame (its path is a folder): headless and
    // screenshot runs end with headless's line and exit 3; the window says it on stderr too.
    void aMapThatCannotBeWrittenAtTheFirstFrame()
    {
        const QString path = m_dir.filePath(QStringLiteral("map-is-a-folder.png"));
        QVERIFY(QDir().mkpath(path));
        const QStringList arguments{"--source", "dir:" + kBumblebee, "--fps", "0", "--frames", "1", "--save-disparity", path};
        const Run headless = run(QStringList{"--headless"} + arguments);
        QCOMPARE(headless.exitCode, 3);
        QVERIFY2(headless.err.startsWith("stereo-avoid: " + path.toUtf8() + ": cannot be written"), headless.err.constData());
        QCOMPARE(headless.err.count('\n'), 1);
        const Run screenshots = run(QStringList{"--screenshot", m_dir.filePath(QStringLiteral("map-shots"))} + arguments,
                                    {{"QT_QPA_PLATFORM", "offscreen"}});
        QCOMPARE(screenshots.exitCode, 3);
        QCOMPARE(ourLines(screenshots.err), QStringList{QString::fromUtf8(headless.err.trimmed())});

        QTemporaryDir config;
        QProcess window;
        QByteArray err;
        startWindow(window, config, err, arguments);
        QTRY_VERIFY_WITH_TIMEOUT(!ourLines(err).isEmpty(), 20000);
        QCOMPARE(window.state(), QProcess::Running);
        window.kill();
        window.waitForFinished();
        QCOMPARE(ourLines(err), QStringList{QString::fromUtf8(headless.err.trimmed())});
    }

    void profiles()
    {
        const QString good = m_dir.filePath(QStringLiteral("near.json"));
        const QString bad = m_dir.filePath(QStringLiteral("bad.json"));
        {
            QFile f(good);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"format":"stereoavoid-settings","version":1,"name":"near","parameters":{"threshold":60,"method":"mean"}})");
            QFile b(bad);
            QVERIFY(b.open(QIODevice::WriteOnly));
            b.write(R"({"format":"stereoavoid-settings","version":1,"parameters":{"threshold":5000}})");
        }
        const Run r = run({"--headless", "--frames", "1", "--fps", "0", "--profile", good, "--rate", "0.3"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o["threshold"].toDouble(), 60.0); // from the profile
        QCOMPARE(o["method"].toString(), QStringLiteral("mean"));
        QCOMPARE(o["rate"].toDouble(), 0.3); // the command line on top
        const Run b = run({"--headless", "--frames", "1", "--profile", bad});
        QCOMPARE(b.exitCode, 3);
        QVERIFY2(QString::fromUtf8(b.err).contains(QLatin1String("field 'threshold'")), b.err.constData());
    }

    void helpAndVersion()
    {
        const Run help = run({"--help"});
        QCOMPARE(help.exitCode, 0);
        for (const char *option : {"--headless", "--disparity", "--threshold", "--rate", "--method", "--invalid",
                                   "--band", "--disparity-scale", "--disparity-invalid"})
            QVERIFY2(help.out.contains(option), option);
        const Run version = run({"--version"});
        QCOMPARE(version.exitCode, 0);
        QVERIFY(version.out.startsWith("stereo-avoid 0."));
    }

    void badUsage_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown option") << QStringList{"--headless", "--speed", "3"} << "Unknown option 'speed'";
        QTest::newRow("rate out of range") << QStringList{"--headless", "--rate", "1.5"}
                                           << "--rate: 1.5 is out of range; allowed: a number from 0 to 1";
        QTest::newRow("negative threshold") << QStringList{"--headless", "--threshold", "-5"}
                                            << "--threshold: -5 is out of range; allowed: a number from 0 to 1024";
        QTest::newRow("threshold not a number") << QStringList{"--headless", "--threshold", "near"}
                                                << "--threshold: 'near' is not a number";
        // SPEC 4a: settings that cannot work are refused, not run.
        QTest::newRow("T at the largest disparity: nothing is ever above it")
            << QStringList{"--headless", "--threshold", "255"}
            << "--threshold: T = 255 px can never be exceeded: the search range is 0..255 px (--min-disparity 0, "
               "--num-disparities 256), so T must be below 255 px";
        QTest::newRow("T out of a smaller search range")
            << QStringList{"--headless", "--num-disparities", "64"} << "T must be below 63 px";
        QTest::newRow("T in metres nearer than the search range reaches")
            << QStringList{"--headless", "--source", "sample", "--threshold", "0.1m"} << "can never be exceeded";
        QTest::newRow("T in metres in a screenshot run")
            << QStringList{"--screenshot", "/tmp/never-written", "--source", "sample", "--threshold", "0.1m"}
            << "can never be exceeded";
        QTest::newRow("a band of no row")
            << QStringList{"--headless", "--disparity", kTeddy, "--disparity-scale", "4", "--band", "0.5,0.501"}
            << "--band: 0.5,0.501 selects no whole row of the 375-row map";
        QTest::newRow("a sweep over an unreachable T")
            << QStringList{"--headless", "--source", "sample", "--sweep", "threshold=200:300:100"}
            << "--sweep threshold=300: --threshold: T = 300 px can never be exceeded";
        QTest::newRow("unknown method") << QStringList{"--headless", "--method", "median"}
                                        << "--method: 'median' is not a valid choice; allowed: mean, threshold or multi";
        QTest::newRow("unknown invalid policy") << QStringList{"--headless", "--invalid", "ignore"}
                                                << "allowed: zero, exclude or obstacle";
        QTest::newRow("band upside down") << QStringList{"--headless", "--band", "0.9,0.1"} << "--band: 0.9,0.1 is out of range";
        QTest::newRow("band with no whole row") << QStringList{"--headless", "--band", "0.5,0.501"}
                                                << "--band: 0.5,0.501 selects no whole row of the 480-row map";
        QTest::newRow("option without its value") << QStringList{"--headless", "--threshold"} << "Missing value after '--threshold'";
        QTest::newRow("stray argument") << QStringList{"--headless", "disp.png"} << "unexpected argument 'disp.png'";
        QTest::newRow("an option given twice") << QStringList{"--headless", "--rate", "0.1", "--rate", "0.3"}
                                               << "--rate is given 2 times";
        QTest::newRow("left without right") << QStringList{"--headless", "--left", "a.png"} << "--left needs --right";
        QTest::newRow("two sources") << QStringList{"--headless", "--disparity", "d.png", "--left", "a.png", "--right", "b.png"}
                                     << "give exactly one";
        QTest::newRow("metres without a calibration")
            << QStringList{"--headless", "--source", "dir:" + kBumblebee, "--threshold", "0.5m"}
            << "--threshold in metres needs a calibration";
        QTest::newRow("block too small for block matching") << QStringList{"--headless", "--block-size", "3"}
                                                            << "--block-size: 3 is too small for block matching";
        QTest::newRow("even block") << QStringList{"--headless", "--block-size", "8"} << "--block-size: 8 is not odd";
        QTest::newRow("unknown matcher") << QStringList{"--headless", "--matcher", "elas"} << "allowed: sad, bm or sgbm";
        QTest::newRow("downscale by 3") << QStringList{"--headless", "--downscale", "3"}
                                        << "--downscale: '3' is not a valid choice; allowed: 1, 2 or 4";
        QTest::newRow("downscale of a given map") << QStringList{"--headless", "--disparity", kTeddy, "--downscale", "2"}
                                                  << "--downscale reduces stereo pairs before matching";
        QTest::newRow("unknown source") << QStringList{"--headless", "--source", "webcam"} << "is not a source; allowed";
        QTest::newRow("zero frames") << QStringList{"--headless", "--frames", "0"} << "--frames: '0'";
        QTest::newRow("negative fps") << QStringList{"--headless", "--fps", "-2"} << "--fps: '-2' is out of range";
        QTest::newRow("sweeping a matcher parameter") << QStringList{"--sweep", "block-size=5:15:2"} << "cannot be swept";
        QTest::newRow("sweep with a bad range") << QStringList{"--sweep", "threshold=90:40:10"} << "FROM <= TO";
        QTest::newRow("report of an unknown kind") << QStringList{"--headless", "--report", "run.txt"} << "neither FILE.csv nor FILE.jsonl";
        QTest::newRow("udp without a port") << QStringList{"--headless", "--udp", "127.0.0.1"} << "--udp: '127.0.0.1' is not HOST:PORT";
        QTest::newRow("negative hold") << QStringList{"--headless", "--hold-frames", "-1"} << "--hold-frames: '-1' is out of range";
        QTest::newRow("bad option without --headless needs no display")
            << QStringList{"--rate", "7"} << "--rate: 7 is out of range";
        // SPEC 5: the watchdog cannot be turned off.
        QTest::newRow("no watchdog") << QStringList{"--headless", "--stale-ms", "0"}
                                     << "--stale-ms: '0' is out of range; allowed: a whole number of milliseconds from 50 to 10000";
        QTest::newRow("a watchdog too long") << QStringList{"--headless", "--stale-ms", "10001"} << "from 50 to 10000";
        QTest::newRow("two sources of one kind") << QStringList{"--headless", "--source", "sample", "--source", "dir:x"}
                                                 << "--source is given 2 times; give it once";
        // The window refuses what the command line gets wrong before it opens, as the other modes do.
        QTest::newRow("window: a malformed source") << QStringList{"--source", "webcam"} << "is not a source; allowed";
        QTest::newRow("window: a single map") << QStringList{"--disparity", "d.png"} << "use it with --headless";
        QTest::newRow("screenshots: a malformed source")
            << QStringList{"--screenshot", "/tmp/never-written", "--source", "v4l2:x"} << "needs a device number";
        QTest::newRow("screenshots: no folder") << QStringList{"--screenshot", ""} << "--screenshot needs the folder";
        QTest::newRow("a window too small") << QStringList{"--screenshot", "/tmp/never-written", "--window-size", "200x100"}
                                            << "--window-size: '200x100' is not WxH from 320x240 to 7680x4320";
        QTest::newRow("a window size that is no size") << QStringList{"--window-size", "big"} << "'big' is not WxH";
        QTest::newRow("a window size without a window") << QStringList{"--headless", "--window-size", "800x600"}
                                                        << "--window-size sizes the operator window; this run has none";
        QTest::newRow("a view that does not exist")
            << QStringList{"--screenshot", "/tmp/never-written", "--screenshot-view", "side"}
            << "--screenshot-view: 'side' is not one of main or teleop";
        QTest::newRow("a window smaller than its layout")
            << QStringList{"--screenshot", "/tmp/never-written", "--window-size", "320x240"}
            << "--window-size: 320x240 is smaller than the operator window can be";
        QTest::newRow("a view without screenshots") << QStringList{"--screenshot-view", "teleop"}
                                                    << "--screenshot-view chooses what --screenshot pictures";
    }

    void badUsage()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, message);
        const Run r = run(arguments);
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.out.isEmpty());
        const QString err = QString::fromUtf8(r.err);
        QVERIFY2(err.contains(message), qPrintable(err));
        QCOMPARE(err.count(QLatin1Char('\n')), 1); // one line
    }

    void badInput_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("problem");
        QTest::newRow("missing file") << "nowhere.png" << "no such file";
        QTest::newRow("not an image") << "readme.png" << "not an image";
        QTest::newRow("truncated PNG") << "truncated.png" << "truncated PNG";
        QTest::newRow("empty file") << "empty.pgm" << "the file is empty";
        QTest::newRow("a directory") << "." << "is a directory";
    }

    void badStereoInput_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("problem");
        const QString teddy = QStringLiteral(STEREOAVOID_TESTS_DATA "/middlebury-teddy/");
        QTest::newRow("left and right of different sizes")
            << QStringList{"--left", kBumblebee + "chair01_left.jpg", "--right", teddy + "im6.png"}
            << "im6.png: is 450x375 but the left image";
        QTest::newRow("missing right image") << QStringList{"--left", kBumblebee + "chair01_left.jpg", "--right", "/no/right.jpg"}
                                             << "/no/right.jpg: no such file";
        QTest::newRow("calibration for other images")
            << QStringList{"--left", teddy + "im2.png", "--right", teddy + "im6.png", "--calibration", kBumblebee + "stereo.yaml"}
            << "640x480";
        QTest::newRow("calibration that is not one")
            << QStringList{"--left", teddy + "im2.png", "--right", teddy + "im6.png", "--calibration", kBumblebee + "notes.txt"}
            << "notes.txt";
        QTest::newRow("missing calibration")
            << QStringList{"--left", teddy + "im2.png", "--right", teddy + "im6.png", "--calibration", "/no/stereo.yaml"}
            << "/no/stereo.yaml";
        // A factory calibration of a 1024x768 Bumblebee2 on the 640x480 one's raw frames.
        QTest::newRow("Triclops calibration of another camera")
            << QStringList{"--left", kBumblebee + "chair01_left.jpg", "--right", kBumblebee + "chair01_right.jpg",
                           "--calibration", STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal"}
            << "triclops.cal (Point Grey's factory calibration: its B-spline warps rectify raw 1024x768 frames): "
               "calibration is for 1024x768 images, the frames are 640x480";
    }

    void badStereoInput()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, problem);
        for (const QString &argument : arguments) {
            if (argument.startsWith(QLatin1String(STEREOAVOID_SHARED_DATA)) && !QFile::exists(argument))
                QSKIP(qPrintable(argument + " is not there (shared data beside the repository)"));
        }
        const Run r = run(QStringList{"--headless"} + arguments);
        QCOMPARE(r.exitCode, 3);
        QVERIFY(r.out.isEmpty());
        const QString err = QString::fromUtf8(r.err);
        QVERIFY2(err.startsWith(QLatin1String("stereo-avoid: ")) && err.contains(problem), qPrintable(err));
        QCOMPARE(err.count(QLatin1Char('\n')), 1);
    }

    void badInput()
    {
        QFETCH(QString, name);
        QFETCH(QString, problem);
        std::ofstream(m_dir.filePath(QStringLiteral("readme.png")).toStdString()) << "plain text\n";
        std::ofstream(m_dir.filePath(QStringLiteral("empty.pgm")).toStdString());
        {
            std::ifstream in(kTeddy.toStdString(), std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            std::ofstream(m_dir.filePath(QStringLiteral("truncated.png")).toStdString(), std::ios::binary)
                << bytes.substr(0, bytes.size() - 100);
        }
        const QString path = m_dir.filePath(name);
        const Run r = run({"--headless", "--disparity", path});
        QCOMPARE(r.exitCode, 3);
        QVERIFY(r.out.isEmpty());
        const QString err = QString::fromUtf8(r.err);
        QVERIFY2(err.startsWith(QStringLiteral("stereo-avoid: ") + path + QStringLiteral(": ")), qPrintable(err));
        QVERIFY2(err.contains(problem), qPrintable(err));
        QCOMPARE(err.count(QLatin1Char('\n')), 1);
    }

    // This machine has no camera at all: the listing says so, with exit 0 and no display.
    void listCamerasWithNoCamera()
    {
        const Run r = run({"--list-cameras"});
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(r.out, QByteArray("no camera found\n"));
    }

    void cameraOptions_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("message"); // after "stereo-avoid: "

        QTest::newRow("exposure not a number") << QStringList{"--source", "v4l2:0", "--exposure", "bright"}
                                               << "--exposure: 'bright' is not a number; allowed: auto or a number";
        QTest::newRow("gain empty") << QStringList{"--source", "v4l2:0", "--gain", ""} << "--gain: '' is not a number";
        QTest::newRow("shutter not finite") << QStringList{"--source", "v4l2:0", "--shutter", "inf"}
                                            << "--shutter: 'inf' is not a number";
        QTest::newRow("white balance one value") << QStringList{"--source", "v4l2:0", "--white-balance", "512"}
                                                 << "--white-balance: '512' is not two values; allowed: auto or U,V";
        QTest::newRow("white balance not numbers") << QStringList{"--source", "v4l2:0", "--white-balance", "a,b"}
                                                   << "--white-balance: 'a,b' is not two numbers";
        QTest::newRow("given twice") << QStringList{"--source", "v4l2:0", "--gain", "1", "--gain", "2"}
                                     << "--gain is given 2 times; give it once";
        QTest::newRow("the sample has no controls") << QStringList{"--exposure", "auto"}
                                                    << "--exposure: sample has no camera controls";
        QTest::newRow("a video has no controls") << QStringList{"--source", "video:x.avi", "--gain", "3"}
                                                 << "--gain: video:x.avi has no camera controls";
        QTest::newRow("a folder has no controls") << QStringList{"--source", "dir:" + kBumblebee, "--shutter", "auto"}
                                                  << "--shutter: dir:" + kBumblebee + " has no camera controls";
        QTest::newRow("a pair has no controls")
            << QStringList{"--left", kBumblebee + "a.png", "--right", kBumblebee + "b.png", "--white-balance", "auto"}
            << "--white-balance: --left/--right (a pair of files) has no camera controls";
        QTest::newRow("a given map has no controls") << QStringList{"--disparity", kTeddy, "--gain", "auto"}
                                                     << "--gain: --disparity (a given map) has no camera controls";
    }

    // A camera setting that cannot work is refused before anything runs, in every mode.
    void cameraOptions()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, message);
        for (const QString &mode : {QStringLiteral("--headless"), QStringLiteral("--screenshot")}) {
            QStringList a = arguments;
            a.prepend(mode);
            if (mode == QLatin1String("--screenshot"))
                a.insert(1, m_dir.filePath(QStringLiteral("camera-shots")));
            const Run r = run(a);
            QCOMPARE(r.exitCode, 2);
            QVERIFY(r.out.isEmpty());
            const QString err = QString::fromUtf8(r.err);
            QVERIFY2(err.startsWith(QStringLiteral("stereo-avoid: ") + message), qPrintable(err));
            QCOMPARE(err.count(QLatin1Char('\n')), 1);
        }
    }

    // A profile's camera settings are named by the profile's key when the source cannot take them.
    void profileCameraSettingsNeedACamera()
    {
        const QString path = m_dir.filePath(QStringLiteral("camera-profile.json"));
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(QJsonDocument(QJsonObject{{"format", "stereoavoid-settings"},
                                             {"version", 1},
                                             {"parameters", QJsonObject{}},
                                             {"camera", QJsonObject{{"gain", "12"}}}})
                       .toJson());
        file.close();
        const Run r = run({"--headless", "--profile", path});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(QString::fromUtf8(r.err).startsWith(QStringLiteral("stereo-avoid: profile %1, key \"camera.gain\": "
                                                                     "sample has no camera controls")
                                                          .arg(path)),
                 r.err.constData());

        const Run bad = run({"--headless", "--profile", path, "--source", "v4l2:0", "--gain", "x"});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY2(bad.err.startsWith("stereo-avoid: --gain: 'x' is not a number"), bad.err.constData());
    }

    // Well-formed camera settings for a camera that is not there: the camera is missing (exit 3),
    // not the option.
    void cameraSettingsForAMissingCamera()
    {
        const Run r = run({"--headless", "--source", "v4l2:97", "--exposure", "auto", "--white-balance", "512,640"});
        QCOMPARE(r.exitCode, 3);
        QVERIFY2(r.err.contains("v4l2:97: no V4L2 camera at /dev/video97"), r.err.constData());
    }

    void helpListsTheCameraOptions()
    {
        const Run r = run({"--help"});
        QCOMPARE(r.exitCode, 0);
        for (const char *option : {"--list-cameras", "--exposure <auto|V>", "--gain <auto|V>", "--shutter <auto|V>",
                                   "--white-balance <auto|U,V>"})
            QVERIFY2(r.out.contains(option), option);
    }

    // --help lists --help-all; it prints the help and the Qt options and ends, with no window.
    void helpAllAddsTheQtOptions()
    {
        const Run r = run({"--help-all"}, {{"QT_QPA_PLATFORM", "no-such-platform"}});
        QCOMPARE(r.exitCode, 0);
        for (const char *text : {"--matcher <NAME>", "--window-size <WxH>", "-platform <VALUE>", "-reverse"})
            QVERIFY2(r.out.contains(text), text);
        QVERIFY(!run({"--help"}).out.contains("-platform <VALUE>"));
    }
};

QTEST_MAIN(TestCli)
#include "tst_cli.moc"
