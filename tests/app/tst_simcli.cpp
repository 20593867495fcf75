// Simulated courses from the command line: sim:COURSE as a source with its truth in every JSON
// line, --evaluate with its table and pictures, and the messages for courses that are wrong.
#include "tests/app/ProgramRun.h"

#include <QFile>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

namespace {

const QString kDeadEnd = QStringLiteral(STEREOAVOID_TESTS_DATA "/courses/short-dead-end.json");
// The test course's small camera: T = 60 px is 0.5 m, as T = 120 px is for the bundled ones.
const QStringList kSmallCamera = {"--threshold", "60", "--num-disparities", "128"};

QByteArray courseWith(const QByteArray &objects, const QByteArray &start = R"({"x": 0, "y": 0, "heading_deg": 0})")
{
    return R"({"name": "bad", "camera": {"width": 64, "height": 48, "focal_px": 50, "baseline_m": 0.12, "height_m": 0.4},
 "robot": {"radius_m": 0.25, "speed_mps": 0.3, "turn_dps": 45, "rate_hz": 10},
 "start": )" + start + R"(, "goal": {"x": 5, "y": 0, "radius_m": 0.5}, "objects": )" + objects + "}";
}

} // namespace

class TestSimCli : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;

private slots:
    // SPEC 4b on the bundled pitched course (0.30 m high, 25 degrees down, open floor ahead):
    // without ground handling the floor near the robot is above T and blocks the center; with
    // the model or the fit every method says forward and no floor pixel is above T.
    void thePitchedCamerasFloorIsNotAnObstacle_data()
    {
        QTest::addColumn<QString>("ground");
        QTest::newRow("off") << "off";
        QTest::newRow("model") << "model";
        QTest::newRow("fit") << "fit";
    }

    void thePitchedCamerasFloorIsNotAnObstacle()
    {
        QFETCH(QString, ground);
        const Run r = run({"--headless", "--source", "sim:pitched", "--ground", ground, "--frames", "2"});
        QCOMPARE(r.exitCode, 0);
        for (const QByteArray &line : r.out.trimmed().split('\n')) {
            const QJsonObject o = QJsonDocument::fromJson(line).object();
            const QJsonObject g = o["ground"].toObject();
            QCOMPARE(g["mode"].toString(), ground);
            // The course's camera is the mount when none is given (fitted: close to it).
            QVERIFY2(std::abs(g["height_m"].toDouble() - 0.30) < (ground == "fit" ? 0.01 : 1e-12), line.constData());
            const QJsonArray windows = o["windows"].toArray();
            const QJsonObject decisions = o["decisions"].toObject();
            if (ground == "off") {
                QVERIFY2(windows[1].toObject()["fraction"].toDouble() > 0.15, line.constData());
                QVERIFY2(decisions["multi"].toString() != "forward", line.constData());
                QCOMPARE(windows[1].toObject()["floor"].toInt(), 0);
                continue;
            }
            QVERIFY(std::abs(g["pitch_deg"].toDouble() - 25.0) < 0.5);
            QCOMPARE(g["fitted"].toBool(), ground == "fit");
            for (const char *method : {"mean", "threshold", "multi"})
                QVERIFY2(decisions[method].toString() == "forward", line.constData());
            for (const QJsonValue &w : windows) {
                QVERIFY2(w.toObject()["floor"].toInt() > 10000, line.constData());
                // A few stray matches at most, and the fill's spread of them along their rows.
                QVERIFY2(w.toObject()["fraction"].toDouble() < 0.002, line.constData());
            }
        }
    }

    // A sweep over the ground modes re-decides each frame with each; the course gives the mount.
    void aSweepComparesTheGroundModes()
    {
        const QString report = m_dir.filePath(QStringLiteral("ground-sweep.csv"));
        const Run r = run({"--source", "sim:pitched", "--frames", "2", "--sweep", "ground=off,model,fit", "--report", report});
        QCOMPARE(r.exitCode, 0);
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 3);
        for (const QByteArray &line : lines) {
            const QJsonObject o = QJsonDocument::fromJson(line).object();
            const bool off = o["setting"].toString() == QLatin1String("ground=off");
            QVERIFY2(o["forward"].toInt() == (off ? 0 : 2), line.constData());
        }
        QFile rows(report);
        QVERIFY(rows.open(QIODevice::ReadOnly));
        QVERIFY(rows.readLine().contains("ground,camera_height_m,camera_pitch_deg,ground_tolerance"));
    }

    // The fit from a mount 20 % too high and 10 degrees off: after 10 frames, within SPEC 4b's
    // 10 % and 2 degrees.
    void theFitFindsTheMountFromAWrongStart()
    {
        const Run r = run({"--headless", "--source", "sim:pitched", "--ground", "fit", "--camera-height", "0.36",
                           "--camera-pitch", "15", "--frames", "10"});
        QCOMPARE(r.exitCode, 0);
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 10);
        const QJsonObject g = QJsonDocument::fromJson(lines.last()).object()["ground"].toObject();
        QVERIFY2(g["fitted"].toBool(), lines.last().constData());
        QVERIFY2(std::abs(g["height_m"].toDouble() - 0.30) <= 0.03, lines.last().constData());
        QVERIFY2(std::abs(g["pitch_deg"].toDouble() - 25.0) <= 2.0, lines.last().constData());
    }

    void aSimulatedSourceGivesItsTruthInEveryLine()
    {
        const Run r = run({"--headless", "--source", "sim:corridor", "--frames", "3"});
        QCOMPARE(r.exitCode, 0);
        const QList<QByteArray> lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 3);
        for (int i = 0; i < 3; ++i) {
            const QJsonObject o = QJsonDocument::fromJson(lines[i]).object();
            QCOMPARE(o["frame"].toInt(), i);
            const QJsonObject sim = o["sim"].toObject();
            QVERIFY2(sim.contains("x") && sim.contains("y") && sim.contains("heading_deg"), lines[i].constData());
            QCOMPARE(sim["collisions"].toInt(), 0);
            // 0.30 m/s at 10 Hz straight down the corridor: 3 cm a tick.
            QVERIFY(std::abs(sim["x"].toDouble() - 0.03 * i) < 1e-9);
            const QJsonObject gt = sim["gt_decisions"].toObject();
            for (const char *method : {"mean", "threshold", "multi"})
                QVERIFY2(!gt[method].toString().isEmpty(), method);
            // The course's camera is the calibration: T in metres works.
            QCOMPARE(o["calibration"].toObject()["focal_px"].toDouble(), 500.0);
        }
    }

    void anUnknownCourseNameListsTheBundledOnes()
    {
        const Run r = run({"--headless", "--source", "sim:hallway"});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("sim:hallway") && r.err.contains("corridor, dead-end, garden, pillar, pitched, room"), r.err);
    }

    void badCoursesExitThreeNamingTheFileAndTheField_data()
    {
        QTest::addColumn<QByteArray>("course");
        QTest::addColumn<QString>("field");
        QTest::newRow("a negative size")
            << courseWith(R"([{"type": "box", "x": 3, "y": 0, "width": -0.5, "depth": 0.5, "height": 1}])")
            << "objects[0].width";
        QTest::newRow("an unknown object type")
            << courseWith(R"([{"type": "cone", "x": 3, "y": 0, "radius": 0.2, "height": 1}])") << "objects[0].type";
        QTest::newRow("a start inside an object")
            << courseWith(R"([{"type": "cylinder", "x": 0.1, "y": 0, "radius": 0.2, "height": 1}])") << "start";
        QTest::newRow("a missing field") << QByteArray(R"({"name": "bad"})") << "camera";
    }

    void badCoursesExitThreeNamingTheFileAndTheField()
    {
        QFETCH(QByteArray, course);
        QFETCH(QString, field);
        const QString path = m_dir.filePath(QStringLiteral("bad.json"));
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
        file.write(course);
        file.close();
        for (const QStringList &arguments : {QStringList{"--headless", "--source", "sim:" + path},
                                             QStringList{"--evaluate", path}}) {
            const Run r = run(arguments);
            QCOMPARE(r.exitCode, 3);
            const QString err = QString::fromUtf8(r.err).trimmed();
            QVERIFY2(err.contains(path) && err.contains(field), qPrintable(err));
            QVERIFY2(!err.contains(QLatin1Char('\n')), qPrintable(err)); // one line
        }
    }

    void evaluateWritesATableAndAPicturePerCourse()
    {
        const QString report = m_dir.filePath(QStringLiteral("evaluation.csv"));
        const Run r = run(QStringList{"--evaluate", kDeadEnd, "--frames", "8", "--report", report} + kSmallCamera);
        QCOMPARE(r.exitCode, 0);
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QList<QByteArray> rows = file.readAll().trimmed().split('\n');
        QCOMPARE(rows.size(), 4);
        QCOMPARE(rows[0], QByteArray("course,method,matcher,reached,time_s,path_m,collisions,turns,rotations,stops,"
                                     "flips_per_min,threshold,rate,min_known,invalid,ground,fill,frames"));
        QVERIFY(rows[1].startsWith("short-dead-end,mean,sad,false,0.8,"));
        QVERIFY(rows[2].startsWith("short-dead-end,threshold,sad,"));
        QVERIFY(rows[3].startsWith("short-dead-end,multi,sad,"));
        QVERIFY(rows[3].endsWith(",60,0.2,0.25,zero,off,near,8")); // the fill the runs had (SPEC 4d's default)
        QCOMPARE(r.err.count("evaluate "), 3); // a progress line per run
        QVERIFY(r.err.contains("evaluate: " + m_dir.filePath(QStringLiteral("evaluation-short-dead-end.png")).toUtf8()));
        const QImage picture(m_dir.filePath(QStringLiteral("evaluation-short-dead-end.png")));
        QVERIFY(!picture.isNull());
    }

    void evaluateAsJsonLines()
    {
        const QString report = m_dir.filePath(QStringLiteral("evaluation.jsonl"));
        const Run r = run(QStringList{"--evaluate", kDeadEnd, "--frames", "5", "--method", "mean", "--fill", "far",
                                      "--report", report}
                          + kSmallCamera);
        QCOMPARE(r.exitCode, 0);
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QList<QByteArray> rows = file.readAll().trimmed().split('\n');
        QCOMPARE(rows.size(), 3); // every method, whatever --method says
        const QJsonObject multi = QJsonDocument::fromJson(rows[2]).object();
        QCOMPARE(multi["method"].toString(), QStringLiteral("multi"));
        QCOMPARE(multi["reached"].toBool(), false);
        QCOMPARE(multi["time_s"].toDouble(), 0.5);
        QVERIFY(multi["path_m"].isDouble());
        QCOMPARE(multi["fill"].toString(), QStringLiteral("far")); // the runs' own fill
    }

    void evaluateRefusesWhatItCannotTake_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("says");
        QTest::newRow("with a source") << QStringList{"--evaluate", "corridor", "--source", "sample"} << "--source";
        QTest::newRow("an unknown name") << QStringList{"--evaluate", "hallway"} << "bundled: corridor";
        QTest::newRow("a report that is neither CSV nor JSON lines")
            << QStringList{"--evaluate", "corridor", "--report", "x.txt"} << "--report";
        QTest::newRow("a swapped simulated source")
            << QStringList{"--headless", "--source", "sim:corridor", "--swap-left-right"} << "--swap-left-right";
    }

    void evaluateRefusesWhatItCannotTake()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, says);
        const Run r = run(arguments);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(QString::fromUtf8(r.err).contains(says), r.err.constData());
    }
};

QTEST_GUILESS_MAIN(TestSimCli)
#include "tst_simcli.moc"
