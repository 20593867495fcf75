// The simulated robot's motion and collision rules (SPEC 4c), one decision tick at a time. The
// robot's speed (0.5 m/s) and sizes are binary fractions, so that "touching" is exact.
#include "core/sim/SimRobot.h"
#include "tests/sim/CourseObjects.h"

#include <QTest>

#include <cmath>
#include <numbers>

using namespace stereoavoid;
using namespace stereoavoid::test;

namespace {

constexpr double kHalfStep = 0.25 * 0.70710678118654752; // speed / (2 rate) along 45 degrees

Course openField(double rateHz = 1.0)
{
    Course course;
    course.name = "open field";
    course.source = "test";
    course.robot.radiusM = 0.25;
    course.robot.speedMps = 0.5;
    course.robot.turnDps = 45;
    course.robot.rateHz = rateHz;
    course.goal = {100, 0, 0.5};
    course.timeLimitS = 1000;
    return course;
}

// A wall across the way at x = 1.25: from x = 1.0 the disc touches it.
Course facingAWall()
{
    Course course = openField();
    course.objects.push_back(wall(1.25, -5, 1.25, 5));
    return course;
}

Direction direction(const QString &name)
{
    const auto d = directionFromString(name.toStdString());
    if (!d)
        qFatal("no direction '%s'", qPrintable(name));
    return *d;
}

void run(SimRobot &robot, const QString &suggestions)
{
    for (const QString &name : suggestions.split(u' ', Qt::SkipEmptyParts))
        robot.step(direction(name));
}

void run(SimRobot &robot, Direction d, int ticks)
{
    for (int i = 0; i < ticks; ++i)
        robot.step(d);
}

bool near(double a, double b)
{
    return std::abs(a - b) < 1e-9;
}

} // namespace

class TestSimRobot : public QObject
{
    Q_OBJECT

private slots:
    void motion_data()
    {
        QTest::addColumn<double>("rate");
        QTest::addColumn<double>("startHeading");
        QTest::addColumn<QString>("suggestions");
        QTest::addColumn<double>("x");
        QTest::addColumn<double>("y");
        QTest::addColumn<double>("heading");
        QTest::addColumn<double>("path");
        QTest::newRow("forward: speed / rate along the heading") << 1.0 << 0.0 << "forward" << 0.5 << 0.0 << 0.0 << 0.5;
        QTest::newRow("forward three times") << 1.0 << 0.0 << "forward forward forward" << 1.5 << 0.0 << 0.0 << 1.5;
        QTest::newRow("forward at 10 Hz moves a tenth") << 10.0 << 0.0 << "forward" << 0.05 << 0.0 << 0.0 << 0.05;
        QTest::newRow("forward heading 90 goes +y") << 1.0 << 90.0 << "forward" << 0.0 << 0.5 << 90.0 << 0.5;
        QTest::newRow("left: turn 45 counter-clockwise, then half a step")
            << 1.0 << 0.0 << "left" << kHalfStep << kHalfStep << 45.0 << 0.25;
        QTest::newRow("right: turn 45 clockwise, then half a step")
            << 1.0 << 0.0 << "right" << kHalfStep << -kHalfStep << -45.0 << 0.25;
        QTest::newRow("left at 10 Hz: 4.5 degrees, 2.5 cm")
            << 10.0 << 0.0 << "left" << 0.025 * std::cos(4.5 * std::numbers::pi / 180) << 0.025 * std::sin(4.5 * std::numbers::pi / 180)
            << 4.5 << 0.025;
        QTest::newRow("left twice: 90 degrees") << 1.0 << 0.0 << "left left" << kHalfStep << kHalfStep + 0.25 << 90.0
                                                 << 0.5;
        QTest::newRow("stop does not move") << 1.0 << 30.0 << "stop stop" << 0.0 << 0.0 << 30.0 << 0.0;
        QTest::newRow("left past 180 wraps to -135") << 1.0 << 180.0 << "left" << -kHalfStep << -kHalfStep << -135.0
                                                      << 0.25;
        QTest::newRow("a start heading of -180 is 180") << 1.0 << -180.0 << "stop" << 0.0 << 0.0 << 180.0 << 0.0;
        QTest::newRow("rotate: 4 ticks of 45 make 180, whatever is suggested meanwhile")
            << 1.0 << 0.0 << "rotate forward left stop" << 0.0 << 0.0 << 180.0 << 0.0;
        QTest::newRow("after a rotation forward goes back") << 1.0 << 0.0 << "rotate rotate rotate rotate forward"
                                                             << -0.5 << 0.0 << 180.0 << 0.5;
        QTest::newRow("a rotate suggested after one ends begins the next")
            << 1.0 << 0.0 << "rotate rotate rotate rotate rotate" << 0.0 << 0.0 << -135.0 << 0.0;
    }

    void motion()
    {
        QFETCH(double, rate);
        QFETCH(double, startHeading);
        QFETCH(QString, suggestions);
        QFETCH(double, x);
        QFETCH(double, y);
        QFETCH(double, heading);
        QFETCH(double, path);
        Course course = openField(rate);
        course.start.headingDeg = startHeading;
        SimRobot robot(course);
        run(robot, suggestions);
        const Pose2 p = robot.pose();
        QVERIFY2(near(p.x, x) && near(p.y, y) && near(p.headingDeg, heading),
                 qPrintable(QStringLiteral("pose (%1, %2, %3)").arg(p.x, 0, 'g', 15).arg(p.y, 0, 'g', 15).arg(p.headingDeg, 0, 'g', 15)));
        QVERIFY(near(robot.pathM(), path));
        QCOMPARE(robot.collisions(), 0);
    }

    void rotationIgnoresSuggestions()
    {
        SimRobot robot(openField(1.0)); // 45 degrees per tick
        robot.step(Direction::Rotate);
        QVERIFY(robot.rotating());
        QCOMPARE(robot.pose().headingDeg, 45.0);
        robot.step(Direction::Forward);
        QCOMPARE(robot.pose().headingDeg, 90.0);
        robot.step(Direction::Stop);
        QCOMPARE(robot.pose().headingDeg, 135.0);
        QVERIFY(robot.rotating());
        robot.step(Direction::Right);
        QCOMPARE(robot.pose().headingDeg, 180.0); // exactly
        QVERIFY(!robot.rotating());
        QCOMPARE(robot.pose().x, 0.0);
        QCOMPARE(robot.pose().y, 0.0);
        QCOMPARE(robot.rotationsBegun(), 1);
        // The counters follow the suggestions: stop and right were suggested once each.
        QCOMPARE(robot.stopTicks(), 1);
        QCOMPARE(robot.turnTicks(), 1);
        QCOMPARE(robot.flips(), 3);
        QCOMPARE(robot.pathM(), 0.0);
    }

    void lastRotationTickTurnsWhatIsLeft_data()
    {
        QTest::addColumn<double>("turnDps");
        QTest::addColumn<double>("rate");
        QTest::addColumn<int>("ticks");
        QTest::addColumn<double>("lastTick");
        QTest::newRow("50 degrees a tick: 50, 100, 150, then 30") << 50.0 << 1.0 << 4 << 30.0;
        QTest::newRow("45 dps at 10 Hz: 40 ticks of 4.5") << 45.0 << 10.0 << 40 << 4.5;
        QTest::newRow("30 dps at 7 Hz: 42 ticks, no rounding tick") << 30.0 << 7.0 << 42 << 30.0 / 7.0;
        QTest::newRow("200 degrees a tick: one tick of 180") << 200.0 << 1.0 << 1 << 180.0;
    }

    void lastRotationTickTurnsWhatIsLeft()
    {
        QFETCH(double, turnDps);
        QFETCH(double, rate);
        QFETCH(int, ticks);
        QFETCH(double, lastTick);
        Course course = openField(rate);
        course.robot.turnDps = turnDps;
        course.start.headingDeg = -90;
        SimRobot robot(course);
        double before = robot.pose().headingDeg;
        for (int i = 0; i < ticks; ++i) {
            QVERIFY2(i == 0 || robot.rotating(), qPrintable(QStringLiteral("stopped rotating after %1 ticks").arg(i)));
            before = robot.pose().headingDeg;
            robot.step(i == 0 ? Direction::Rotate : Direction::Forward); // forward is ignored while it rotates
        }
        QVERIFY(!robot.rotating());
        QVERIFY(near(robot.pose().headingDeg, 90.0));
        QVERIFY(near(normalizedHeading(robot.pose().headingDeg - before), lastTick));
        QCOMPARE(robot.rotationsBegun(), 1);
    }

    void pushingIntoAWallIsOneCollision()
    {
        SimRobot robot(facingAWall());
        run(robot, Direction::Forward, 2); // x = 1.0: the disc touches the wall, which is allowed
        QCOMPARE(robot.pose().x, 1.0);
        QCOMPARE(robot.collisions(), 0);
        run(robot, Direction::Forward, 10);
        QCOMPARE(robot.pose().x, 1.0);
        QCOMPARE(robot.collisions(), 1);
        QCOMPARE(robot.collisionPoses().size(), std::size_t(1));
        QCOMPARE(robot.collisionPoses().front().x, 1.0);
        QCOMPARE(robot.pathM(), 1.0);
        QCOMPARE(robot.ticks(), 12);
    }

    void movingAwayAndBackIsTwoCollisions()
    {
        SimRobot robot(facingAWall());
        run(robot, "forward forward forward"); // the third is blocked: 1
        run(robot, "rotate rotate rotate rotate forward rotate rotate rotate rotate forward");
        QCOMPARE(robot.pose().x, 1.0);
        QCOMPARE(robot.pose().headingDeg, 0.0);
        QCOMPARE(robot.collisions(), 1);
        run(robot, "forward forward");
        QCOMPARE(robot.collisions(), 2);
        QCOMPARE(robot.collisionPoses().size(), std::size_t(2));
    }

    void turningAwayWithoutMovingIsNoNewCollision()
    {
        SimRobot robot(facingAWall());
        run(robot, "forward forward forward"); // 1
        // Stop, a full turn and turning on the spot make no translation: still the same collision.
        run(robot, "stop rotate rotate rotate rotate rotate rotate rotate rotate forward");
        QCOMPARE(robot.collisions(), 1);
        QCOMPARE(robot.pathM(), 1.0);
    }

    void blockedTurnKeepsTheTurn()
    {
        Course course = facingAWall();
        course.start.x = 1.0; // touching
        SimRobot robot(course);
        robot.step(Direction::Left);
        QCOMPARE(robot.pose().headingDeg, 45.0);
        QCOMPARE(robot.pose().x, 1.0);
        QCOMPARE(robot.pose().y, 0.0);
        QCOMPARE(robot.collisions(), 1);
        // Turned away to 90 degrees it slides along the wall: a translation made.
        robot.step(Direction::Left);
        QCOMPARE(robot.pose().headingDeg, 90.0);
        QVERIFY(near(robot.pose().y, 0.25));
        QCOMPARE(robot.collisions(), 1);
        QCOMPARE(robot.turnTicks(), 2);
    }

    void longStepCannotJumpAThinPost()
    {
        Course course = openField();
        course.robot.speedMps = 2.0; // a 2 m step over a 6 cm post
        CourseObject post;
        post.type = CourseObject::Type::Cylinder;
        post.x = 1.25;
        post.radius = 0.03;
        post.height = 1;
        course.objects.push_back(post);
        SimRobot robot(course);
        robot.step(Direction::Forward);
        QCOMPARE(robot.pose().x, 0.0);
        QCOMPARE(robot.collisions(), 1);
    }

    void goalReachedInclusive()
    {
        Course course = openField();
        course.goal = {1.5, 0, 0.5};
        SimRobot robot(course);
        robot.step(Direction::Forward); // 1.0 from the goal
        QVERIFY(!robot.reachedGoal());
        robot.step(Direction::Forward); // exactly goal.radius_m
        QVERIFY(robot.reachedGoal());
        QVERIFY(robot.finished());
        // The run has ended: further ticks change nothing.
        robot.step(Direction::Forward);
        QCOMPARE(robot.ticks(), 2);
        QCOMPARE(robot.pose().x, 1.0);

        course.goal.radiusM = 0.49;
        SimRobot shortOfIt(course);
        run(shortOfIt, Direction::Forward, 2);
        QVERIFY(!shortOfIt.reachedGoal());
    }

    void timeLimit_data()
    {
        QTest::addColumn<double>("rate");
        QTest::addColumn<double>("limit");
        QTest::addColumn<int>("ticks");
        QTest::newRow("1 s at 10 Hz: 10 ticks") << 10.0 << 1.0 << 10;
        QTest::newRow("120 s at 10 Hz: 1200 ticks") << 10.0 << 120.0 << 1200;
        QTest::newRow("1.05 s at 10 Hz: the 11th tick reaches it") << 10.0 << 1.05 << 11;
        QTest::newRow("0.3 s at 10 Hz: 3 ticks, no rounding tick") << 10.0 << 0.3 << 3;
        QTest::newRow("a limit shorter than a tick: 1 tick") << 1.0 << 0.25 << 1;
    }

    void timeLimit()
    {
        QFETCH(double, rate);
        QFETCH(double, limit);
        QFETCH(int, ticks);
        Course course = openField(rate);
        course.timeLimitS = limit;
        SimRobot robot(course);
        for (int i = 0; i < ticks; ++i) {
            QVERIFY2(!robot.timeUp(), qPrintable(QStringLiteral("time up after %1 ticks").arg(i)));
            QVERIFY(near(robot.timeS(), i / rate));
            robot.step(Direction::Stop);
        }
        QVERIFY(robot.timeUp());
        QVERIFY(robot.finished());
        robot.step(Direction::Forward);
        QCOMPARE(robot.ticks(), ticks);
        QCOMPARE(robot.pose().x, 0.0);
        QCOMPARE(robot.stopTicks(), ticks);
    }

    void flips_data()
    {
        QTest::addColumn<QString>("suggestions");
        QTest::addColumn<int>("flips");
        QTest::addColumn<int>("turns");
        QTest::addColumn<int>("stops");
        QTest::newRow("steady forward: no flips") << "forward forward forward" << 0 << 0 << 0;
        QTest::newRow("one change") << "forward left" << 1 << 1 << 0;
        QTest::newRow("four changes") << "forward forward left left forward right right right stop" << 4 << 5 << 1;
        QTest::newRow("left, right, left: every tick") << "left right left right" << 3 << 4 << 0;
        QTest::newRow("changes during a rotation count") << "rotate stop rotate forward stop" << 4 << 0 << 2;
    }

    void flips()
    {
        QFETCH(QString, suggestions);
        QFETCH(int, flips);
        QFETCH(int, turns);
        QFETCH(int, stops);
        SimRobot robot(openField(2.0));
        QCOMPARE(robot.flipsPerMinute(), 0.0);
        run(robot, suggestions);
        QCOMPARE(robot.flips(), flips);
        QCOMPARE(robot.turnTicks(), turns);
        QCOMPARE(robot.stopTicks(), stops);
        const double minutes = robot.ticks() / 2.0 / 60.0;
        QVERIFY(near(robot.flipsPerMinute(), flips / minutes));
    }

    void pathAndReset()
    {
        Course course = facingAWall();
        course.start = {0, 0.5, 0};
        SimRobot robot(course);
        QCOMPARE(robot.path().size(), std::size_t(1));
        run(robot, "forward forward forward rotate left stop");
        QCOMPARE(robot.path().size(), std::size_t(7));
        QCOMPARE(robot.path().front().y, 0.5);
        QCOMPARE(robot.path()[1].x, 0.5);
        QCOMPARE(robot.path().back().headingDeg, robot.pose().headingDeg);
        QCOMPARE(robot.collisions(), 1);
        robot.reset();
        QCOMPARE(robot.pose().x, 0.0);
        QCOMPARE(robot.pose().y, 0.5);
        QCOMPARE(robot.ticks(), 0);
        QCOMPARE(robot.collisions(), 0);
        QCOMPARE(robot.pathM(), 0.0);
        QCOMPARE(robot.flips(), 0);
        QCOMPARE(robot.rotationsBegun(), 0);
        QVERIFY(!robot.rotating());
        QCOMPARE(robot.path().size(), std::size_t(1));
        QVERIFY(robot.collisionPoses().empty());
    }

    void headingNormalisation_data()
    {
        QTest::addColumn<double>("in");
        QTest::addColumn<double>("out");
        QTest::newRow("180 stays") << 180.0 << 180.0;
        QTest::newRow("-180 is 180") << -180.0 << 180.0;
        QTest::newRow("190 is -170") << 190.0 << -170.0;
        QTest::newRow("-190 is 170") << -190.0 << 170.0;
        QTest::newRow("540 is 180") << 540.0 << 180.0;
        QTest::newRow("360 is 0") << 360.0 << 0.0;
        QTest::newRow("-45 stays") << -45.0 << -45.0;
    }

    void headingNormalisation()
    {
        QFETCH(double, in);
        QFETCH(double, out);
        QCOMPARE(normalizedHeading(in), out);
    }
};

QTEST_GUILESS_MAIN(TestSimRobot)
#include "tst_simrobot.moc"
