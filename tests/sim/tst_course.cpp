// The course file (SPEC 4c): every bad course is refused with one line that names the file and
// the field; a good course parses with its defaults; the footprint geometry of each object type.
#include "core/sim/Course.h"
#include "tests/sim/CourseObjects.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QRandomGenerator>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace stereoavoid;
using namespace stereoavoid::test;

namespace {

// The SPEC's example course, except that the box is 0.5 m deep (its near face at x = 2.75, a
// binary fraction, so that "touching" is exact).
const char *const kGoodCourse = R"({"name": "corridor",
 "camera": {"width": 640, "height": 480, "focal_px": 500, "baseline_m": 0.12, "height_m": 0.40, "pitch_deg": 0},
 "robot": {"radius_m": 0.25, "speed_mps": 0.30, "turn_dps": 45, "rate_hz": 10},
 "start": {"x": 0, "y": 0, "heading_deg": 0},
 "goal": {"x": 10, "y": 0, "radius_m": 0.5},
 "time_limit_s": 90, "seed": 7,
 "floor": {"texture": "checker"},
 "objects": [
   {"type": "box", "x": 3, "y": 0.5, "width": 0.6, "depth": 0.5, "height": 0.8, "yaw_deg": 30, "texture": "noise"},
   {"type": "cylinder", "x": 5, "y": -0.4, "radius": 0.2, "height": 1.0, "texture": "plain"},
   {"type": "wall", "x1": -1, "y1": 1.5, "x2": 12, "y2": 1.5, "height": 1.2, "texture": "noise"}]})";

QJsonObject goodCourse()
{
    return QJsonDocument::fromJson(kGoodCourse).object();
}

// Sets (or, for a path alone, removes) one field of a JSON value: "camera.focal_px",
// "objects[2].width".
QJsonValue edited(QJsonValue value, QStringView path, const QJsonValue &replacement)
{
    if (path.isEmpty())
        return replacement;
    qsizetype end = 0;
    while (end < path.size() && path[end] != u'.' && path[end] != u'[')
        ++end;
    if (path.startsWith(u'[')) {
        const qsizetype close = path.indexOf(u']');
        const int index = path.mid(1, close - 1).toInt();
        QStringView rest = path.mid(close + 1);
        if (rest.startsWith(u'.'))
            rest = rest.mid(1);
        QJsonArray array = value.toArray();
        array[index] = edited(array.at(index), rest, replacement);
        return array;
    }
    const QString key = path.left(end).toString();
    QStringView rest = path.mid(end);
    if (rest.startsWith(u'.'))
        rest = rest.mid(1);
    QJsonObject object = value.toObject();
    if (rest.isEmpty() && replacement.isUndefined())
        object.remove(key);
    else
        object[key] = edited(object.value(key), rest, replacement);
    return object;
}

// "camera.width=640.5; objects[0].x=-1; -seed": sets, or removes with a leading '-'.
QByteArray courseWith(const QString &edits)
{
    QJsonValue root = goodCourse();
    for (const QString &edit : edits.split(u';', Qt::SkipEmptyParts)) {
        const QString e = edit.trimmed();
        if (e.startsWith(u'-')) {
            root = edited(root, QStringView(e).mid(1), QJsonValue(QJsonValue::Undefined));
            continue;
        }
        const qsizetype eq = e.indexOf(u'=');
        const QByteArray valueJson = "[" + e.mid(eq + 1).toUtf8() + "]";
        root = edited(root, QStringView(e).left(eq), QJsonDocument::fromJson(valueJson).array().at(0));
    }
    return QJsonDocument(root.toObject()).toJson(QJsonDocument::Compact);
}

QString name(SurfaceTexture texture)
{
    return QString::fromLatin1(toString(texture).data());
}

QString name(CourseObject::Type type)
{
    return QString::fromLatin1(toString(type).data());
}

} // namespace

Q_DECLARE_METATYPE(stereoavoid::CourseObject)


class TestCourse : public QObject
{
    Q_OBJECT

private slots:
    void goodCourseParses()
    {
        const auto course = parseCourse(kGoodCourse, "courses/corridor.json");
        QVERIFY2(course, course ? "" : course.error().c_str());
        QCOMPARE(course->name, std::string("corridor"));
        QCOMPARE(course->source, std::string("courses/corridor.json"));
        QCOMPARE(course->camera.width, 640);
        QCOMPARE(course->camera.height, 480);
        QCOMPARE(course->camera.focalPx, 500.0);
        QCOMPARE(course->camera.baselineM, 0.12);
        QCOMPARE(course->camera.heightM, 0.40);
        QCOMPARE(course->robot.radiusM, 0.25);
        QCOMPARE(course->robot.speedMps, 0.30);
        QCOMPARE(course->robot.turnDps, 45.0);
        QCOMPARE(course->robot.rateHz, 10.0);
        QCOMPARE(course->goal.x, 10.0);
        QCOMPARE(course->goal.radiusM, 0.5);
        QCOMPARE(course->timeLimitS, 90.0);
        QCOMPARE(course->seed, 7u);
        QCOMPARE(name(course->floorTexture), QStringLiteral("checker"));
        QCOMPARE(course->objects.size(), std::size_t(3));
        const CourseObject &b = course->objects[0];
        QCOMPARE(name(b.type), QStringLiteral("box"));
        QCOMPARE(b.x, 3.0);
        QCOMPARE(b.width, 0.6);
        QCOMPARE(b.depth, 0.5);
        QCOMPARE(b.yawDeg, 30.0);
        QCOMPARE(name(course->objects[1].type), QStringLiteral("cylinder"));
        QCOMPARE(course->objects[1].radius, 0.2);
        QCOMPARE(name(course->objects[1].texture), QStringLiteral("plain"));
        QCOMPARE(name(course->objects[2].type), QStringLiteral("wall"));
        QCOMPARE(course->objects[2].x2, 12.0);
        QCOMPARE(course->objects[2].height, 1.2);
    }

    void defaults()
    {
        const QByteArray json = courseWith("-time_limit_s; -seed; -floor; -camera.pitch_deg; -objects[0].yaw_deg;"
                                           "-objects[0].texture; -objects[1].texture; -objects[2].texture");
        const auto course = parseCourse(json, "minimal.json");
        QVERIFY2(course, course ? "" : course.error().c_str());
        QCOMPARE(course->timeLimitS, 120.0);
        QCOMPARE(course->seed, 1u);
        QCOMPARE(name(course->floorTexture), QStringLiteral("noise"));
        QCOMPARE(course->camera.pitchDeg, 0.0);
        QCOMPARE(course->objects[0].yawDeg, 0.0);
        for (const CourseObject &o : course->objects)
            QCOMPARE(name(o.texture), QStringLiteral("noise"));
        // A floor object without a texture is the default too, and an open field has no objects.
        QVERIFY(parseCourse(courseWith("floor={}"), "x.json"));
        const auto open = parseCourse(courseWith("objects=[]"), "x.json");
        QVERIFY(open);
        QVERIFY(open->objects.empty());
        QVERIFY(parseCourse(courseWith(R"(description="a corridor with a box")"), "x.json"));
    }

    void badCourse_data()
    {
        QTest::addColumn<QString>("edits");
        QTest::addColumn<QString>("message");
        QTest::newRow("missing name") << "-name" << "x.json: name: missing";
        QTest::newRow("empty name") << R"(name="  ")" << "x.json: name: must not be empty";
        QTest::newRow("missing camera") << "-camera" << "x.json: camera: missing";
        QTest::newRow("missing focal length") << "-camera.focal_px" << "x.json: camera.focal_px: missing";
        QTest::newRow("focal length as a string")
            << R"(camera.focal_px="500")" << R"(x.json: camera.focal_px: must be a number (got "500"))";
        QTest::newRow("zero focal length") << "camera.focal_px=0" << "x.json: camera.focal_px: must be > 0 (got 0)";
        QTest::newRow("negative baseline")
            << "camera.baseline_m=-0.12" << "x.json: camera.baseline_m: must be > 0 (got -0.12)";
        QTest::newRow("camera on the floor") << "camera.height_m=0" << "x.json: camera.height_m: must be > 0 (got 0)";
        QTest::newRow("width not whole")
            << "camera.width=640.5" << "x.json: camera.width: must be a whole number from 16 to 8192 (got 640.5)";
        QTest::newRow("height too small")
            << "camera.height=8" << "x.json: camera.height: must be a whole number from 16 to 8192 (got 8)";
        QTest::newRow("pitch straight down")
            << "camera.pitch_deg=90" << "x.json: camera.pitch_deg: must be > -90 and < 90 (got 90)";
        QTest::newRow("misspelt camera field")
            << "camera.focal=500"
            << "x.json: camera.focal: unknown field; allowed: width, height, focal_px, baseline_m, height_m, pitch_deg";
        QTest::newRow("missing robot") << "-robot" << "x.json: robot: missing";
        QTest::newRow("robot radius missing") << "-robot.radius_m" << "x.json: robot.radius_m: missing";
        QTest::newRow("zero speed") << "robot.speed_mps=0" << "x.json: robot.speed_mps: must be > 0 (got 0)";
        QTest::newRow("negative turn rate") << "robot.turn_dps=-45" << "x.json: robot.turn_dps: must be > 0 (got -45)";
        QTest::newRow("zero decision rate") << "robot.rate_hz=0" << "x.json: robot.rate_hz: must be > 0 (got 0)";
        QTest::newRow("robot is not an object") << "robot=3" << "x.json: robot: must be an object (got 3)";
        QTest::newRow("missing start") << "-start" << "x.json: start: missing";
        QTest::newRow("start without heading") << "-start.heading_deg" << "x.json: start.heading_deg: missing";
        QTest::newRow("missing goal") << "-goal" << "x.json: goal: missing";
        QTest::newRow("zero goal radius") << "goal.radius_m=0" << "x.json: goal.radius_m: must be > 0 (got 0)";
        QTest::newRow("zero time limit") << "time_limit_s=0" << "x.json: time_limit_s: must be > 0 (got 0)";
        QTest::newRow("negative seed")
            << "seed=-1" << "x.json: seed: must be a whole number from 0 to 4294967295 (got -1)";
        QTest::newRow("unknown floor texture")
            << R"(floor={"texture": "grass"})"
            << "x.json: floor.texture: unknown texture 'grass'; allowed: noise, checker, plain";
        QTest::newRow("misspelt top-level field")
            << "time_limit=60"
            << "x.json: time_limit: unknown field; allowed: name, description, camera, robot, start, goal, "
               "time_limit_s, seed, floor, objects";
        QTest::newRow("missing objects") << "-objects" << "x.json: objects: missing (an array; it may be empty)";
        QTest::newRow("objects not an array") << "objects={}" << "x.json: objects: must be an array (got an object)";
        QTest::newRow("object not an object") << "objects[1]=3" << "x.json: objects[1]: must be an object (got 3)";
        QTest::newRow("negative box width")
            << "objects[0].width=-0.3" << "x.json: objects[0].width: must be > 0 (got -0.3)";
        QTest::newRow("box without depth") << "-objects[0].depth" << "x.json: objects[0].depth: missing";
        QTest::newRow("zero cylinder radius")
            << "objects[1].radius=0" << "x.json: objects[1].radius: must be > 0 (got 0)";
        QTest::newRow("negative wall height")
            << "objects[2].height=-1.2" << "x.json: objects[2].height: must be > 0 (got -1.2)";
        QTest::newRow("object without type")
            << "-objects[1].type" << "x.json: objects[1].type: missing; allowed: box, cylinder, wall";
        QTest::newRow("unknown object type")
            << R"(objects[1].type="cone")" << "x.json: objects[1].type: unknown type 'cone'; allowed: box, cylinder, wall";
        QTest::newRow("unknown object texture")
            << R"(objects[0].texture="marble")"
            << "x.json: objects[0].texture: unknown texture 'marble'; allowed: noise, checker, plain";
        QTest::newRow("texture not a string")
            << "objects[2].texture=1"
            << "x.json: objects[2].texture: must be a string (got 1); allowed: noise, checker, plain";
        QTest::newRow("a cylinder's radius on a box")
            << "objects[0].radius=0.2"
            << "x.json: objects[0].radius: unknown field for a box; allowed: type, x, y, width, depth, height, "
               "yaw_deg, texture";
        QTest::newRow("wall of no length")
            << "objects[2].x2=-1; objects[2].y2=1.5"
            << "x.json: objects[2]: a wall's two ends must differ (both are (-1, 1.5))";
        QTest::newRow("start inside the box")
            << "start.x=3; start.y=0.5" << "x.json: start: the robot's disc (radius 0.25 m) overlaps objects[0] (box)";
        QTest::newRow("start's disc over the wall")
            << "start.y=1.3" << "x.json: start: the robot's disc (radius 0.25 m) overlaps objects[2] (wall)";
        QTest::newRow("start's disc over the cylinder, a bigger robot")
            << "start.x=4.5; start.y=-0.4; robot.radius_m=0.5"
            << "x.json: start: the robot's disc (radius 0.5 m) overlaps objects[1] (cylinder)";
    }

    void badCourse()
    {
        QFETCH(QString, edits);
        QFETCH(QString, message);
        const auto course = parseCourse(courseWith(edits), "x.json");
        QVERIFY2(!course, "accepted");
        QCOMPARE(QString::fromStdString(course.error()), message);
        QVERIFY(!message.contains(u'\n'));
    }

    void startTouchingAnObjectIsFine()
    {
        // The box's near face is at x = 2.75 (y from 0.2 to 0.8 with no yaw); a disc of 0.25 at
        // x = 2.5 touches it.
        const auto course = parseCourse(courseWith("objects[0].yaw_deg=0; start.x=2.5; start.y=0.5"), "x.json");
        QVERIFY2(course, course ? "" : course.error().c_str());
        const auto overlapping = parseCourse(courseWith("objects[0].yaw_deg=0; start.x=2.5078125; start.y=0.5"), "x.json");
        QVERIFY(!overlapping);
    }

    void notJson_data()
    {
        QTest::addColumn<QByteArray>("text");
        QTest::newRow("cut short") << QByteArray(R"({"name": "x", )");
        QTest::newRow("a trailing comma") << QByteArray(R"({"name": "x",})");
        QTest::newRow("empty") << QByteArray();
    }

    void notJson()
    {
        QFETCH(QByteArray, text);
        QJsonParseError error;
        QJsonDocument::fromJson(text, &error);
        QVERIFY(error.error != QJsonParseError::NoError);
        const auto course = parseCourse(text, "courses/x.json");
        QVERIFY(!course);
        QCOMPARE(QString::fromStdString(course.error()),
                 QStringLiteral("courses/x.json: not JSON: %1 at offset %2").arg(error.errorString()).arg(error.offset));
    }

    // Every bundled course cut anywhere before its closing brace, or with bytes overwritten, is
    // refused naming the file; nothing throws and nothing falls back to a default.
    void truncatedAndGarbage()
    {
        for (const char *name : {"corridor", "dead-end", "garden", "pillar", "pitched", "room"}) {
            QFile file(QStringLiteral(STEREOAVOID_TEST_DATA "/../courses/%1.json").arg(QLatin1String(name)));
            QVERIFY2(file.open(QIODevice::ReadOnly), qPrintable(file.fileName()));
            const QByteArray whole = file.readAll();
            const std::string source = std::string("courses/") + name + ".json";
            QVERIFY(parseCourse(whole, source));
            const qsizetype end = whole.lastIndexOf('}');
            for (qsizetype cut = 0; cut <= end; ++cut) {
                const auto course = parseCourse(whole.left(cut), source);
                QVERIFY2(!course, qPrintable(QStringLiteral("%1 cut at %2 was read").arg(name).arg(cut)));
                QVERIFY2(course.error().starts_with(source + ": "), course.error().c_str());
            }
            QRandomGenerator rng(5);
            for (int round = 0; round < 100; ++round) {
                QByteArray garbage = whole;
                for (int i = 0; i < 4; ++i)
                    garbage[rng.bounded(garbage.size())] = static_cast<char>(rng.bounded(256));
                const auto course = parseCourse(garbage, source);
                QVERIFY2(course || course.error().starts_with(source + ": "), course ? "" : course.error().c_str());
            }
        }
    }

    void notAnObject()
    {
        const auto course = parseCourse("[1, 2]", "x.json");
        QVERIFY(!course);
        QCOMPARE(course.error(), std::string("x.json: not a course: expected a JSON object"));
    }

    void readsFiles()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const std::string good = dir.filePath("good.json").toStdString();
        QFile file(QString::fromStdString(good));
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(kGoodCourse);
        file.close();
        const auto course = readCourseFile(good);
        QVERIFY2(course, course ? "" : course.error().c_str());
        QCOMPARE(course->source, good);

        const std::string bad = dir.filePath("bad.json").toStdString();
        QFile badFile(QString::fromStdString(bad));
        QVERIFY(badFile.open(QIODevice::WriteOnly));
        badFile.write(courseWith("objects[0].width=-0.3"));
        badFile.close();
        const auto refused = readCourseFile(bad);
        QVERIFY(!refused);
        QCOMPARE(refused.error(), bad + ": objects[0].width: must be > 0 (got -0.3)");

        const std::string missing = dir.filePath("none.json").toStdString();
        QCOMPARE(readCourseFile(missing).error(), missing + ": no such file");
        QCOMPARE(readCourseFile(dir.path().toStdString()).error(), dir.path().toStdString() + ": is a folder, not a course file");
    }

    void footprintDistance_data()
    {
        QTest::addColumn<CourseObject>("object");
        QTest::addColumn<double>("x");
        QTest::addColumn<double>("y");
        QTest::addColumn<double>("distance");
        // A box 2 m deep (x) and 1 m wide (y) at the origin.
        const CourseObject b = box(0, 0, 2, 1, 1, 0);
        QTest::newRow("box: inside") << b << 0.5 << 0.2 << 0.0;
        QTest::newRow("box: on its face (touching)") << b << 1.0 << 0.3 << 0.0;
        QTest::newRow("box: in front of its face") << b << 2.0 << 0.0 << 1.0;
        QTest::newRow("box: beside it") << b << 0.0 << -1.25 << 0.75;
        QTest::newRow("box: off a corner") << b << 4.0 << 4.5 << 5.0;
        // Turned by 90 degrees its depth runs along y.
        const CourseObject turned = box(1, 1, 2, 1, 1, 90);
        QTest::newRow("turned box: depth along y") << turned << 1.0 << 2.5 << 0.5;
        QTest::newRow("turned box: width along x") << turned << 1.8 << 1.0 << 0.3;
        QTest::newRow("turned box: inside") << turned << 1.4 << 1.9 << 0.0;
        const CourseObject b45 = box(0, 0, 2, 2, 1, 45);
        QTest::newRow("box at 45 degrees: its corner on the x axis") << b45 << 2.0 << 0.0 << 2.0 - std::sqrt(2.0);
        const CourseObject c = cylinder(1, 1, 0.5);
        QTest::newRow("cylinder: inside") << c << 1.2 << 1.0 << 0.0;
        QTest::newRow("cylinder: on its rim (touching)") << c << 1.0 << 0.5 << 0.0;
        QTest::newRow("cylinder: outside") << c << 4.0 << 5.0 << 4.5;
        const CourseObject w = wall(0, 0, 4, 0);
        QTest::newRow("wall: on it") << w << 2.0 << 0.0 << 0.0;
        QTest::newRow("wall: beside it") << w << 2.0 << 1.5 << 1.5;
        QTest::newRow("wall: past its end") << w << 5.0 << 0.0 << 1.0;
        QTest::newRow("wall: off its first end") << w << -3.0 << 4.0 << 5.0;
        const CourseObject slanted = wall(0, 0, 3, 4);
        QTest::newRow("slanted wall: perpendicular") << slanted << 4.0 << -3.0 << 5.0;
    }

    void footprintDistance()
    {
        QFETCH(CourseObject, object);
        QFETCH(double, x);
        QFETCH(double, y);
        QFETCH(double, distance);
        const double d = stereoavoid::footprintDistance(object, x, y);
        QVERIFY2(std::abs(d - distance) < 1e-12, qPrintable(QStringLiteral("%1, expected %2").arg(d).arg(distance)));
        // A segment of no length is the point.
        QVERIFY(std::abs(stereoavoid::footprintDistance(object, x, y, x, y) - distance) < 1e-12);
    }

    void sweptDistance_data()
    {
        QTest::addColumn<CourseObject>("object");
        QTest::addColumn<QList<double>>("segment");
        QTest::addColumn<double>("distance");
        QTest::newRow("through a thin cylinder") << cylinder(1, 0, 0.03) << QList<double>{0, 0, 2, 0} << 0.0;
        QTest::newRow("past a cylinder") << cylinder(1, 1, 0.5) << QList<double>{0, 0, 2, 0} << 0.5;
        QTest::newRow("short of a cylinder") << cylinder(3, 0, 0.5) << QList<double>{0, 0, 2, 0} << 0.5;
        QTest::newRow("across a wall") << wall(1, -1, 1, 1) << QList<double>{0, 0, 2, 0} << 0.0;
        QTest::newRow("along a wall") << wall(0, 1, 4, 1) << QList<double>{0, 0, 2, 0} << 1.0;
        QTest::newRow("towards a wall's end") << wall(3, 0, 3, 5) << QList<double>{0, 0, 2, 0} << 1.0;
        QTest::newRow("through a box") << box(1, 0, 0.2, 0.2, 1, 30) << QList<double>{0, 0, 2, 0} << 0.0;
        QTest::newRow("past a box's corner") << box(1, 1, 1, 1, 1, 0) << QList<double>{0, 0, 2, 0} << 0.5;
        QTest::newRow("beside a turned box") << box(1, 2, 2, 1, 1, 90) << QList<double>{-1, 0, 3, 0} << 1.0;
    }

    void sweptDistance()
    {
        QFETCH(CourseObject, object);
        QFETCH(QList<double>, segment);
        QFETCH(double, distance);
        const double d = stereoavoid::footprintDistance(object, segment[0], segment[1], segment[2], segment[3]);
        QVERIFY2(std::abs(d - distance) < 1e-12, qPrintable(QStringLiteral("%1, expected %2").arg(d).arg(distance)));
    }

    void touchingIsNotOverlapping()
    {
        Course course;
        course.objects = {wall(0, 1, 4, 1), cylinder(10, 0, 0.5)};
        QVERIFY(!overlappingObject(course, 2, 0.5, 0.5));                 // touches the wall
        QCOMPARE(overlappingObject(course, 2, 0.5078125, 0.5), std::optional<std::size_t>(0));
        QVERIFY(!overlappingObject(course, 9, 0, 0.5));                   // touches the cylinder
        QCOMPARE(overlappingObject(course, 9.25, 0, 0.5), std::optional<std::size_t>(1));
        QVERIFY(!overlappingObjectAlong(course, 0, 0.5, 4, 0.5, 0.5));    // slides along the wall
        QCOMPARE(overlappingObjectAlong(course, 0, 0, 12, 0, 0.25), std::optional<std::size_t>(1));
    }
};

QTEST_GUILESS_MAIN(TestCourse)
#include "tst_course.moc"
