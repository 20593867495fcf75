// A simulated course as a frame source: frames and ticks in lockstep, the suggestion decided on a
// frame moves the robot before the next, the truth travels with each frame, and the names that
// sim:COURSE takes.
#include "core/sim/BundledCourses.h"
#include "core/sim/SimSource.h"

#include "core/calibration/CalibrationReader.h"

#include <QTemporaryDir>
#include <QTest>

#include <future>

using namespace stereoavoid;

namespace {

Course openRoom()
{
    Course c;
    c.name = "open";
    c.source = "test:open";
    c.camera.width = 64;
    c.camera.height = 48;
    c.camera.focalPx = 50;
    c.goal = {5.0, 0.0, 0.5};
    c.timeLimitS = 2.0;
    return c;
}

struct Opened {
    QTemporaryDir folder;
    std::unique_ptr<SimSource> source;
};

std::unique_ptr<Opened> open(Course course, bool paced = false)
{
    auto o = std::make_unique<Opened>();
    o->source = std::make_unique<SimSource>(std::move(course), SimSource::Options{paced, o->folder.path().toStdString()});
    if (auto opened = o->source->open(); !opened)
        qWarning() << opened.error().c_str();
    return o;
}

DriveCommand command(long long sequence, Direction direction)
{
    DriveCommand c;
    c.sequence = sequence;
    c.suggestion = direction;
    return c;
}

} // namespace

class TestSimSource : public QObject
{
    Q_OBJECT

private slots:
    void eachFrameCarriesItsTruth()
    {
        auto o = open(openRoom());
        auto pair = o->source->grab(std::chrono::seconds(1));
        QVERIFY(pair);
        QCOMPARE(pair->left.size(), cv::Size(64, 48));
        QVERIFY(pair->truth);
        QCOMPARE(pair->truth->disparity.size(), pair->left.size());
        QCOMPARE(pair->truth->x, 0.0);
        QCOMPARE(QString::fromStdString(pair->origin), QStringLiteral("sim:open#0"));
        // The calibration saved for it is the course's camera.
        auto calibration = readCalibration(o->source->calibrationFile());
        QVERIFY2(calibration, calibration ? "" : calibration.error().c_str());
        QCOMPARE(calibration->focalLength(), 50.0);
        QVERIFY(std::abs(calibration->baseline() - 0.12) < 1e-9);
    }

    void theNextFrameWaitsForTheSuggestion()
    {
        auto o = open(openRoom());
        auto first = o->source->grab(std::chrono::seconds(1));
        QVERIFY(first);
        // Not driven yet: no next frame, however long the wait (bounded by the drive wait).
        auto early = o->source->grab(std::chrono::milliseconds(30));
        QVERIFY(!early);
        QCOMPARE(early.error().kind, GrabError::Kind::Timeout);
        o->source->robotDrive()->drive(command(first->sequence, Direction::Forward));
        auto second = o->source->grab(std::chrono::seconds(1));
        QVERIFY(second);
        // 0.30 m/s at 10 Hz: 3 cm along x.
        QVERIFY(std::abs(second->truth->x - 0.03) < 1e-9);
    }

    void aSecondCommandForAFrameIsIgnored()
    {
        auto o = open(openRoom());
        auto first = o->source->grab(std::chrono::seconds(1));
        o->source->robotDrive()->drive(command(first->sequence, Direction::Forward));
        o->source->robotDrive()->drive(command(first->sequence, Direction::Forward)); // a re-decision
        QCOMPARE(o->source->snapshot().path.size(), std::size_t(2)); // the start and one tick
    }

    void theOperatorsStopHoldsTheRobot()
    {
        auto o = open(openRoom());
        auto first = o->source->grab(std::chrono::seconds(1));
        DriveCommand stop = command(first->sequence, Direction::Forward);
        stop.operatorStop = true;
        o->source->robotDrive()->drive(stop);
        const SimSnapshot s = o->source->snapshot();
        QCOMPARE(s.pose.x, 0.0);
        QCOMPARE(s.results.stops, 1);
        QVERIFY(s.acting == Direction::Stop);
    }

    void hysteresisRunsInSimulatedTime()
    {
        auto o = open(openRoom());
        // Forward is held first; then left must last 3 frames before it acts.
        for (long long i = 0; i < 5; ++i) {
            auto pair = o->source->grab(std::chrono::seconds(1));
            QVERIFY(pair);
            DriveCommand c = command(pair->sequence, i == 0 ? Direction::Forward : Direction::Left);
            c.hold.holdFrames = 3;
            o->source->robotDrive()->drive(c);
        }
        const SimSnapshot s = o->source->snapshot();
        QCOMPARE(s.results.turns, 2); // ticks 3 and 4; ticks 1 and 2 still went forward
    }

    void resetDiscardsTheSuggestionOfAFrameTakenBefore()
    {
        auto o = open(openRoom());
        auto first = o->source->grab(std::chrono::seconds(1));
        o->source->robotDrive()->drive(command(first->sequence, Direction::Forward));
        auto second = o->source->grab(std::chrono::seconds(1));
        o->source->robotDrive()->resetRobot();
        // The suggestion on the frame rendered before the reset must not move the new run.
        o->source->robotDrive()->drive(command(second->sequence, Direction::Forward));
        QCOMPARE(o->source->snapshot().pose.x, 0.0);
        auto third = o->source->grab(std::chrono::seconds(1));
        QVERIFY(third);
        QCOMPARE(third->truth->x, 0.0);
    }

    void unpacedRunsEndAtTheTimeLimit()
    {
        auto o = open(openRoom()); // 2 s at 10 Hz: 20 ticks
        long long frames = 0;
        for (;;) {
            auto pair = o->source->grab(std::chrono::seconds(1));
            if (!pair) {
                QCOMPARE(pair.error().kind, GrabError::Kind::EndOfStream);
                QVERIFY2(pair.error().message.find("time limit of 2 s reached") != std::string::npos,
                         pair.error().message.c_str());
                break;
            }
            o->source->robotDrive()->drive(command(pair->sequence, Direction::Stop));
            QVERIFY(++frames <= 20);
        }
        QCOMPARE(frames, 20LL);
    }

    void closingEndsAWaitForTheSuggestion()
    {
        auto o = open(openRoom(), true);
        QVERIFY(o->source->grab(std::chrono::seconds(1)));
        auto waiting = std::async(std::launch::async, [&] { return o->source->grab(std::chrono::hours(1)); });
        QTest::qWait(50); // well inside one wait for the suggestion
        o->source->close();
        auto ended = waiting.get();
        QVERIFY(!ended);
        // Closed while waiting (or, on a slow machine, before it began): never a wait run out.
        QVERIFY2(ended.error().kind != GrabError::Kind::Timeout, ended.error().message.c_str());
    }

    void courseNames_data()
    {
        QTest::addColumn<QString>("course");
        QTest::addColumn<int>("kind"); // -1: fine; else the SourceError kind
        QTest::addColumn<QString>("says");
        QTest::newRow("a bundled course") << "corridor" << -1 << "";
        QTest::newRow("an unknown name lists the bundled ones")
            << "hallway" << int(SourceError::Kind::BadSpec) << "bundled: corridor, dead-end, garden, pillar, pitched, room";
        QTest::newRow("no name") << "" << int(SourceError::Kind::BadSpec) << "needs a course";
        QTest::newRow("a .json name is a file") << "hallway.json" << int(SourceError::Kind::Unavailable) << "hallway.json";
        QTest::newRow("a path is a file") << "courses/hallway" << int(SourceError::Kind::Unavailable) << "courses/hallway";
    }

    void courseNames()
    {
        QFETCH(QString, course);
        QFETCH(int, kind);
        QFETCH(QString, says);
        auto loaded = loadCourse(course.toStdString());
        if (kind < 0) {
            QVERIFY2(loaded, loaded ? "" : loaded.error().message.c_str());
            QCOMPARE(QString::fromStdString(loaded->name), course);
            return;
        }
        QVERIFY(!loaded);
        QCOMPARE(int(loaded.error().kind), kind);
        QVERIFY2(QString::fromStdString(loaded.error().message).contains(says), loaded.error().message.c_str());
    }

    void everyBundledCourseIsAGoodCourse()
    {
        const std::vector<std::string> names = bundledCourseNames();
        QCOMPARE(names.size(), std::size_t(6));
        for (const std::string &name : names) {
            auto loaded = loadCourse(name);
            QVERIFY2(loaded, loaded ? name.c_str() : loaded.error().message.c_str());
            QCOMPARE(loaded->source, "sim:" + name);
        }
    }
};

QTEST_GUILESS_MAIN(TestSimSource)
#include "tst_simsource.moc"
