// Closed loop on a simulated course: the suggestion moves the robot, and the runs of an
// evaluation come back per course and method, the same whether they ran in parallel or not.
#include "core/pipeline/CourseEvaluation.h"

#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;

namespace {

const std::string kDeadEnd = STEREOAVOID_TESTS_DATA "/courses/short-dead-end.json";

// The test course's camera is 320x240 with f = 250 px: T = 60 px is the paper's 0.5 m.
EvaluationOptions smallCameraOptions(const QTemporaryDir &folder)
{
    EvaluationOptions o;
    o.settings.decision.threshold = 60;
    o.settings.matcher.range.numDisparities = 128;
    o.calibrationFolder = folder.path().toStdString();
    return o;
}

} // namespace

class TestCourseEvaluation : public QObject
{
    Q_OBJECT

private slots:
    void multiTurnsBackFromAWallWithoutACollision()
    {
        auto course = readCourseFile(kDeadEnd);
        QVERIFY2(course, course ? "" : course.error().c_str());
        QTemporaryDir folder;
        EvaluationOptions options = smallCameraOptions(folder);
        options.settings.decision.method = DecisionMethod::Multi;
        auto run = runCourse(*course, options);
        QVERIFY2(run, run ? "" : run.error().c_str());
        QCOMPARE(run->results.collisions, 0);
        QVERIFY(run->results.rotations >= 1);
        QVERIFY(run->results.reached); // the goal is behind the start
        // It went towards the wall before it turned: the path's farthest x is past the middle.
        double farthest = 0;
        for (const Pose2 &p : run->path)
            farthest = std::max(farthest, p.x);
        QVERIFY2(farthest > 0.6 && farthest < 1.6 - course->robot.radiusM, qPrintable(QString::number(farthest)));
    }

    void runsComeBackPerCourseAndMethodWhateverTheThreads()
    {
        auto course = readCourseFile(kDeadEnd);
        QVERIFY(course);
        QTemporaryDir folder;
        EvaluationOptions options = smallCameraOptions(folder);
        options.frameLimit = 25;
        options.threads = 1;
        int calls = 0;
        auto serial = evaluateCourses({*course}, options, [&](const CourseRun &, int done, int total) {
            ++calls;
            QCOMPARE(total, 3);
            QCOMPARE(done, calls);
        });
        QVERIFY2(serial, serial ? "" : serial.error().c_str());
        QCOMPARE(calls, 3);
        options.threads = 3;
        auto parallel = evaluateCourses({*course}, options);
        QVERIFY(parallel);
        QCOMPARE(serial->size(), std::size_t(3));
        const DecisionMethod order[] = {DecisionMethod::Mean, DecisionMethod::Threshold, DecisionMethod::Multi};
        for (std::size_t i = 0; i < 3; ++i) {
            QVERIFY((*serial)[i].method == order[i]);
            QVERIFY((*parallel)[i].method == order[i]);
            QCOMPARE((*serial)[i].frames, 25LL);
            // Deterministic: the same course, settings and method drive the same path.
            QCOMPARE((*parallel)[i].path.size(), (*serial)[i].path.size());
            QCOMPARE((*parallel)[i].path.back().x, (*serial)[i].path.back().x);
            QCOMPARE((*parallel)[i].path.back().headingDeg, (*serial)[i].path.back().headingDeg);
        }
    }

    void thresholdInMetresBecomesEachCoursesPixels()
    {
        auto course = readCourseFile(kDeadEnd);
        QVERIFY(course);
        QTemporaryDir folder;
        EvaluationOptions options = smallCameraOptions(folder);
        options.thresholdMetres = 0.5;
        options.frameLimit = 1;
        auto run = runCourse(*course, options);
        QVERIFY(run);
        QVERIFY(std::abs(run->settings.decision.threshold - 250 * 0.12 / 0.5) < 1e-9);
    }

    void settingsThatDoNotFitAreRefused()
    {
        auto course = readCourseFile(kDeadEnd);
        QVERIFY(course);
        QTemporaryDir folder;
        EvaluationOptions options = smallCameraOptions(folder);
        options.settings.matcher.blockSize = 4; // even: no matcher takes it
        auto run = runCourse(*course, options);
        QVERIFY(!run);
        QVERIFY2(QString::fromStdString(run.error()).contains(QStringLiteral("short-dead-end.json")), run.error().c_str());
    }
};

QTEST_GUILESS_MAIN(TestCourseEvaluation)
#include "tst_courseevaluation.moc"
