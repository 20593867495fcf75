// The course renderer (SPEC 4c): exact ground truth (a fronto-parallel wall, the floor of SPEC 4b
// with and without pitch, sky), object ids against an independent ray cast, both views seeing
// one world, byte-identical renders, the project's SAD matcher on noise and on a plain wall, and
// the course's calibration. Rendered at 320x240 where the size does not matter.
#include "core/sim/CourseRenderer.h"
#include "core/stereo/sad/SadBlockMatcher.h"
#include "tests/sim/CourseObjects.h"

#include <opencv2/imgproc.hpp>

#include <QTest>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <numbers>

using namespace stereoavoid;
using namespace stereoavoid::test;

namespace {

constexpr double kF = 250;   // px, at 320x240
constexpr double kB = 0.12;  // m
constexpr double kH = 0.40;  // m
constexpr double kFB = kF * kB;
// Tolerances, named: the ground truth is exact up to float rounding; block matching on a
// matchable texture is right within a pixel almost everywhere.
constexpr double kExact = 1e-3;      // px
constexpr double kMatchTolerance = 1.0; // px
constexpr double kMatchedRight = 0.95;

// As the renderer turns degrees into radians, so that a pose computed here is the renderer's to the bit.
constexpr double deg(double d) { return d * (std::numbers::pi / 180.0); }

Course testCourse(double pitchDeg = 0)
{
    Course course;
    course.name = "test";
    course.source = "sim:test";
    course.camera = {320, 240, kF, kB, kH, pitchDeg};
    course.seed = 11;
    return course;
}

// A wall across the view at `distance` ahead of a robot at `pose`, 2 halfWidth wide.
Course facingWall(double distance, const Pose2 &pose, SurfaceTexture texture = SurfaceTexture::Noise,
                  double halfWidth = 6, double height = 1.2)
{
    Course course = testCourse();
    const double c = std::cos(deg(pose.headingDeg)), s = std::sin(deg(pose.headingDeg));
    const double cx = pose.x + distance * c, cy = pose.y + distance * s;
    course.objects.push_back(
        wall(cx + halfWidth * s, cy - halfWidth * c, cx - halfWidth * s, cy + halfWidth * c, height, texture));
    return course;
}

// SPEC 4b's floor disparity, with cy = H/2 - 0.5.
double floorDisparity(const Course &course, int v)
{
    const SimCamera &c = course.camera;
    const double theta = deg(c.pitchDeg), cy = c.height / 2.0 - 0.5;
    return (c.baselineM / c.heightM) * (c.focalPx * std::sin(theta) + (v - cy) * std::cos(theta));
}

bool identical(const cv::Mat &a, const cv::Mat &b)
{
    return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous()
        && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// The ray of pixel (u, v) in the world, written out from SPEC 4c on its own (not the renderer's
// code): camera x right, y down, z forward; the camera pitched down by theta, turned by psi.
struct WorldRay {
    double ox, oy, oz, dx, dy, dz;
};

WorldRay worldRay(const Course &course, const Pose2 &pose, int u, int v, bool rightView)
{
    const SimCamera &c = course.camera;
    const double x = (u + 0.5 - c.width / 2.0) / c.focalPx, y = (v + 0.5 - c.height / 2.0) / c.focalPx;
    const double th = deg(c.pitchDeg), ps = deg(pose.headingDeg);
    // In the robot frame (forward, left, up): forward (cos th, 0, -sin th), right (0, -1, 0),
    // down (-sin th, 0, -cos th).
    const double f = std::cos(th) - y * std::sin(th), l = -x, up = -std::sin(th) - y * std::cos(th);
    WorldRay r;
    r.dx = f * std::cos(ps) - l * std::sin(ps);
    r.dy = f * std::sin(ps) + l * std::cos(ps);
    r.dz = up;
    r.ox = pose.x + (rightView ? c.baselineM * std::sin(ps) : 0.0);
    r.oy = pose.y - (rightView ? c.baselineM * std::cos(ps) : 0.0);
    r.oz = c.heightM;
    return r;
}

// Where a ray first meets an object, or infinity: the plain geometry of SPEC 4c written out on its
// own. `ambiguous` is set where a nudge of 1e-6 could change the answer (grazing rays, edges).
double referenceDepth(const CourseObject &o, const WorldRay &r, bool &ambiguous)
{
    constexpr double eps = 1e-6;
    switch (o.type) {
    case CourseObject::Type::Cylinder: {
        const double ox = r.ox - o.x, oy = r.oy - o.y;
        const double a = r.dx * r.dx + r.dy * r.dy, b = ox * r.dx + oy * r.dy;
        const double disc = b * b - a * (ox * ox + oy * oy - o.radius * o.radius);
        if (disc >= 0 && a > 0) {
            if (std::sqrt(disc) / a < eps)
                ambiguous = true; // grazes the side
            const double t = (-b - std::sqrt(disc)) / a, z = r.oz + t * r.dz;
            if (std::abs(z - o.height) < eps || std::abs(z) < eps)
                ambiguous = true;
            if (t > 0 && z >= 0 && z <= o.height)
                return t;
        }
        if (r.oz > o.height && r.dz < 0) { // the top, from above
            const double t = (o.height - r.oz) / r.dz;
            const double rho = std::hypot(ox + t * r.dx, oy + t * r.dy);
            if (std::abs(rho - o.radius) < eps)
                ambiguous = true;
            if (rho <= o.radius)
                return t;
        }
        return INFINITY;
    }
    case CourseObject::Type::Wall: {
        const double ex = o.x2 - o.x1, ey = o.y2 - o.y1;
        const double den = r.dx * ey - r.dy * ex;
        if (std::abs(den) < 1e-12)
            return INFINITY;
        const double qx = o.x1 - r.ox, qy = o.y1 - r.oy;
        const double t = (qx * ey - qy * ex) / den, s = (qx * r.dy - qy * r.dx) / den;
        if (t <= 0)
            return INFINITY;
        const double z = r.oz + t * r.dz;
        if (std::abs(s) < eps || std::abs(s - 1) < eps || std::abs(z) < eps || std::abs(z - o.height) < eps)
            ambiguous = true;
        return s >= 0 && s <= 1 && z >= 0 && z <= o.height ? t : INFINITY;
    }
    case CourseObject::Type::Box: {
        const double c = std::cos(deg(o.yawDeg)), sn = std::sin(deg(o.yawDeg));
        const double px = r.ox - o.x, py = r.oy - o.y;
        const double p[3] = {c * px + sn * py, -sn * px + c * py, r.oz};
        const double d[3] = {c * r.dx + sn * r.dy, -sn * r.dx + c * r.dy, r.dz};
        const double lo[3] = {-o.depth / 2, -o.width / 2, 0}, hi[3] = {o.depth / 2, o.width / 2, o.height};
        double entries[3], enter = -INFINITY, leave = INFINITY;
        for (int i = 0; i < 3; ++i) {
            if (d[i] == 0) {
                if (p[i] < lo[i] || p[i] > hi[i])
                    return INFINITY;
                entries[i] = -INFINITY;
                continue;
            }
            const double t0 = (lo[i] - p[i]) / d[i], t1 = (hi[i] - p[i]) / d[i];
            entries[i] = std::min(t0, t1);
            enter = std::max(enter, entries[i]);
            leave = std::min(leave, std::max(t0, t1));
        }
        std::sort(entries, entries + 3);
        if (std::abs(enter - leave) < eps || entries[2] - entries[1] < eps)
            ambiguous = true; // along an edge or through a corner
        return enter <= leave && enter > 0 ? enter : INFINITY;
    }
    }
    return INFINITY;
}

} // namespace

class TestCourseRenderer : public QObject
{
    Q_OBJECT

private slots:
    void frontoParallelWall_data()
    {
        QTest::addColumn<double>("distance");
        QTest::addColumn<double>("heading");
        QTest::newRow("2 m ahead, heading 0") << 2.0 << 0.0;
        QTest::newRow("3.5 m ahead, heading 0") << 3.5 << 0.0;
        QTest::newRow("2.5 m ahead, heading 90 (the wall along x)") << 2.5 << 90.0;
        QTest::newRow("1.75 m ahead, heading 180") << 1.75 << 180.0;
        QTest::newRow("4 m ahead, heading -63") << 4.0 << -63.0;
    }

    void frontoParallelWall()
    {
        QFETCH(double, distance);
        QFETCH(double, heading);
        const Pose2 pose{1.0, -2.0, heading};
        const Course course = facingWall(distance, pose);
        const RenderedFrame frame = CourseRenderer(course).render(pose);
        QCOMPARE(frame.left.type(), CV_8UC1);
        QCOMPARE(frame.right.type(), CV_8UC1);
        QCOMPARE(frame.disparity.type(), CV_32FC1);
        QCOMPARE(frame.objectId.type(), CV_32SC1);
        QCOMPARE(frame.left.size(), cv::Size(320, 240));

        const double wallD = kFB / distance;
        int wallPixels = 0, floorPixels = 0, skyPixels = 0;
        for (int v = 0; v < 240; ++v) {
            // The rows of the wall: from its top (1.2 m) to its foot, seen from 0.4 m.
            const double y = (v + 0.5 - 120.0) / kF;
            const int expected = y < -0.8 / distance ? kSkyId : (y <= 0.4 / distance ? 1 : kFloorId);
            const bool boundary = std::abs(y + 0.8 / distance) < 1e-9 || std::abs(y - 0.4 / distance) < 1e-9;
            for (int u = 0; u < 320; ++u) {
                const int id = frame.objectId.at<int>(v, u);
                const float d = frame.disparity.at<float>(v, u);
                if (!boundary && id != expected)
                    QFAIL(qPrintable(QStringLiteral("(%1, %2): id %3, expected %4").arg(u).arg(v).arg(id).arg(expected)));
                if (id == 1) {
                    ++wallPixels;
                    if (std::abs(d - wallD) > kExact)
                        QFAIL(qPrintable(QStringLiteral("wall (%1, %2): d %3, expected %4").arg(u).arg(v).arg(d).arg(wallD)));
                } else if (id == kFloorId) {
                    ++floorPixels;
                    if (std::abs(d - floorDisparity(course, v)) > kExact)
                        QFAIL(qPrintable(QStringLiteral("floor (%1, %2): d %3").arg(u).arg(v).arg(d)));
                } else {
                    ++skyPixels;
                    QCOMPARE(id, kSkyId);
                    QCOMPARE(d, 0.0f);
                }
            }
        }
        QVERIFY(wallPixels > 320 * 40);
        QVERIFY(floorPixels > 0);
        QVERIFY(skyPixels > 0);
    }

    void floor_data()
    {
        QTest::addColumn<double>("pitch");
        QTest::addColumn<double>("heading");
        QTest::newRow("pitch 0") << 0.0 << 0.0;
        QTest::newRow("pitch 5 down") << 5.0 << 0.0;
        QTest::newRow("pitch 15 down, heading 37") << 15.0 << 37.0;
        QTest::newRow("pitch 3 up, heading -150") << -3.0 << -150.0;
        QTest::newRow("pitch 40 down: the whole view is floor") << 40.0 << 0.0;
    }

    void floor()
    {
        QFETCH(double, pitch);
        QFETCH(double, heading);
        const Course course = testCourse(pitch);
        const RenderedFrame frame = CourseRenderer(course).render({2.0, 3.0, heading});
        const double farthest = kFB / kMaxSurfaceDepthM; // d at 50 m: nearer is floor, beyond is sky
        int floorPixels = 0;
        for (int v = 0; v < 240; ++v) {
            const double expected = floorDisparity(course, v);
            for (int u = 0; u < 320; ++u) {
                const int id = frame.objectId.at<int>(v, u);
                const float d = frame.disparity.at<float>(v, u);
                if (expected > farthest + 1e-6) {
                    QCOMPARE(id, kFloorId);
                    if (std::abs(d - expected) > kExact)
                        QFAIL(qPrintable(QStringLiteral("(%1, %2): d %3, expected %4").arg(u).arg(v).arg(d).arg(expected)));
                    ++floorPixels;
                } else if (expected < farthest - 1e-6) {
                    QCOMPARE(id, kSkyId);
                    QCOMPARE(d, 0.0f);
                }
            }
        }
        QVERIFY(floorPixels > 0);
        // Sky and floor are the same in both views where no object is: the sky is at infinity
        // (the same grey at the same pixel), and a floor row is a shifted copy.
        for (int v = 0; v < 240; ++v)
            for (int u = 0; u < 320; ++u)
                if (frame.objectId.at<int>(v, u) == kSkyId && frame.left.at<uchar>(v, u) != frame.right.at<uchar>(v, u))
                    QFAIL(qPrintable(QStringLiteral("sky (%1, %2) differs between the views").arg(u).arg(v)));
    }

    // Every pixel's id and depth are those of the nearest surface its ray meets, found here by
    // trying every object (reference code below): the renderer's culling drops nothing, also for
    // a long wall whose middle lies behind the robot while one end is in view.
    void idsAgreeWithAnIndependentRayCast_data()
    {
        QTest::addColumn<double>("pitch");
        QTest::addColumn<double>("heading");
        QTest::newRow("pitch 0, heading 0") << 0.0 << 0.0;
        QTest::newRow("pitch 12, heading 123") << 12.0 << 123.0;
        QTest::newRow("pitch -5, heading 180 (bearings wrap behind)") << -5.0 << 180.0;
        QTest::newRow("pitch 30, heading -91") << 30.0 << -91.0;
        QTest::newRow("pitch 3, heading -25 (the long wall ahead on the right)") << 3.0 << -25.0;
    }

    void idsAgreeWithAnIndependentRayCast()
    {
        QFETCH(double, pitch);
        QFETCH(double, heading);
        Course course = testCourse(pitch);
        // 48 posts on three rings around the robot, some thin, some wide; taller than the camera.
        for (int i = 0; i < 48; ++i) {
            const double r = 0.8 + (i % 3) * 1.3, a = deg(i * 7.5 + (i % 3) * 2.0);
            course.objects.push_back(cylinder(r * std::cos(a), r * std::sin(a), i % 4 == 0 ? 0.2 : 0.03, 1.0));
        }
        // Boxes all around, turned, some lower than the camera (their tops in view).
        for (int i = 0; i < 8; ++i) {
            const double r = 1.7 + (i % 3) * 0.9, a = deg(i * 45.0 + 20.0);
            course.objects.push_back(box(r * std::cos(a), r * std::sin(a), 0.4, 0.7, i % 2 ? 0.3 : 0.9, i * 37.0));
        }
        course.objects.push_back(wall(-6, 1, 2, -1, 0.7)); // passes 0.49 m beside the robot, its middle behind
        course.objects.push_back(wall(4, -3, 4.5, 3, 1.4));
        course.objects.push_back(cylinder(1.6, -0.9, 0.35, 0.25)); // a low drum ahead, its top in view
        const Pose2 pose{0, 0, heading};
        const RenderedFrame frame = CourseRenderer(course).render(pose);
        int checked = 0, onObjects = 0;
        for (int v = 0; v < 240; ++v) {
            for (int u = 0; u < 320; ++u) {
                const WorldRay ray = worldRay(course, pose, u, v, false);
                double best = ray.dz < 0 ? -ray.oz / ray.dz : INFINITY;
                if (best > kMaxSurfaceDepthM)
                    best = INFINITY;
                int id = std::isinf(best) ? kSkyId : kFloorId;
                bool ambiguous = std::abs(best - kMaxSurfaceDepthM) < 1e-6;
                double second = INFINITY;
                for (std::size_t k = 0; k < course.objects.size(); ++k) {
                    const double t = referenceDepth(course.objects[k], ray, ambiguous);
                    if (t < best) {
                        second = best;
                        best = t;
                        id = static_cast<int>(k) + 1;
                    } else {
                        second = std::min(second, t);
                    }
                }
                if (ambiguous || std::abs(second - best) < 1e-6)
                    continue;
                ++checked;
                onObjects += id > 0 ? 1 : 0;
                if (frame.objectId.at<int>(v, u) != id)
                    QFAIL(qPrintable(QStringLiteral("(%1, %2): id %3, expected %4").arg(u).arg(v).arg(frame.objectId.at<int>(v, u)).arg(id)));
                if (id != kSkyId && std::abs(frame.disparity.at<float>(v, u) - kFB / best) > kExact)
                    QFAIL(qPrintable(QStringLiteral("(%1, %2): d %3, expected %4").arg(u).arg(v).arg(frame.disparity.at<float>(v, u)).arg(kFB / best)));
            }
        }
        QVERIFY(checked > 320 * 240 * 98 / 100);
        QVERIFY(onObjects > 320 * 20);
    }

    void objectIdsOfEachType()
    {
        Course course = testCourse();
        course.objects = {box(3.0, 0.0, 0.5, 0.5, 0.8, 0.0), cylinder(4.0, 1.5, 0.3, 1.0),
                          wall(2.0, -2.0, 6.0, -2.0, 1.0), wall(-3, -1, -3, 1, 2.0) /* behind: never seen */,
                          box(5.0, 0.0, 0.5, 2.0, 2.0, 0.0) /* behind the first box */};
        const RenderedFrame frame = CourseRenderer(course).render({0, 0, 0});
        const int row = 120; // just below the horizon: rays almost level, at 0.4 m height
        // The box's front face at x = 2.75, seen around the centre column.
        for (int u = 150; u < 170; ++u) {
            QCOMPARE(frame.objectId.at<int>(row, u), 1);
            QVERIFY(std::abs(frame.disparity.at<float>(row, u) - kFB / 2.75) < kExact);
        }
        // The wall at y = -2 to the right: depth 2 / x at column x = (u + 0.5 - 160) / f.
        for (int u = 260; u < 300; ++u) {
            const double x = (u + 0.5 - 160) / kF;
            QCOMPARE(frame.objectId.at<int>(row, u), 3);
            QVERIFY(std::abs(frame.disparity.at<float>(row, u) - kFB * x / 2.0) < kExact);
        }
        // The cylinder's axis at bearing atan(1.5 / 4) to the left.
        const int uc = static_cast<int>(std::lround(-1.5 / 4.0 * kF + 160 - 0.5));
        QCOMPARE(frame.objectId.at<int>(row, uc), 2);
        {
            // Where the column's ray, (1, -x) per metre of depth seen from above, meets the circle.
            const double x = (uc + 0.5 - 160) / kF, ox = -4.0, oy = -1.5;
            const double a = 1 + x * x, b = ox - oy * x, c = ox * ox + oy * oy - 0.3 * 0.3;
            const double depth = (-b - std::sqrt(b * b - a * c)) / a;
            QVERIFY(std::abs(frame.disparity.at<float>(row, uc) - kFB / depth) < kExact);
        }
        // The wide box behind the first one shows beside it; the wall behind the robot nowhere.
        QCOMPARE(frame.objectId.at<int>(row, 120), 5);
        QVERIFY(std::abs(frame.disparity.at<float>(row, 120) - kFB / 4.75) < kExact);
        QCOMPARE(cv::countNonZero(frame.objectId == 4), 0);
        // The box's top is seen from above when the camera stands higher than the box.
        course.camera.heightM = 1.5;
        const RenderedFrame above = CourseRenderer(course).render({0, 0, 0});
        const int topRow = static_cast<int>(std::lround(kF * (1.5 - 0.8) / 3.0 + 120 - 0.5)); // 3 m ahead, 0.8 m high
        QCOMPARE(above.objectId.at<int>(topRow, 160), 1);
        QVERIFY(std::abs(above.disparity.at<float>(topRow, 160) - kFB / 3.0) < 0.2);
    }

    // Textures are fixed to the world: a fronto-parallel wall at an integer disparity d shows the
    // same grey at (u, v) on the left and (u - d, v) on the right.
    void bothViewsSeeOneWorld_data()
    {
        QTest::addColumn<double>("distance");
        QTest::addColumn<int>("texture");
        QTest::newRow("noise at 2 m, d = 15") << 2.0 << int(SurfaceTexture::Noise);
        QTest::newRow("noise at 3 m, d = 10") << 3.0 << int(SurfaceTexture::Noise);
        QTest::newRow("checker at 2.5 m, d = 12") << 2.5 << int(SurfaceTexture::Checker);
        QTest::newRow("plain at 1.5 m, d = 20") << 1.5 << int(SurfaceTexture::Plain);
    }

    void bothViewsSeeOneWorld()
    {
        QFETCH(double, distance);
        QFETCH(int, texture);
        const Pose2 pose{0, 0, 0};
        const Course course = facingWall(distance, pose, SurfaceTexture(texture));
        const RenderedFrame frame = CourseRenderer(course).render(pose);
        const int d = static_cast<int>(std::lround(kFB / distance));
        int compared = 0, equal = 0, offByMore = 0;
        for (int v = 0; v < 240; ++v) {
            for (int u = d; u < 320; ++u) {
                if (frame.objectId.at<int>(v, u) != 1)
                    continue;
                ++compared;
                const int diff = std::abs(frame.left.at<uchar>(v, u) - frame.right.at<uchar>(v, u - d));
                equal += diff == 0 ? 1 : 0;
                offByMore += diff > 1 ? 1 : 0;
            }
        }
        QVERIFY(compared > 10000);
        QCOMPARE(offByMore, 0);
        QVERIFY2(equal >= compared * 999 / 1000, qPrintable(QStringLiteral("%1 of %2 equal").arg(equal).arg(compared)));
    }

    // A checker wall along the side, seen at grazing angles: each of its squares has the same grey
    // in both views, also where its contrast fades with distance (the footprint that sets the fade
    // is the left camera's, for both views).
    void sideWallLooksTheSameFromBothCameras()
    {
        Course course = testCourse();
        course.objects.push_back(wall(0.5, 1.5, 30, 1.5, 1.5, SurfaceTexture::Checker));
        const RenderedFrame frame = CourseRenderer(course).render({0, 0, 0});
        int squares = 0, unequal = 0, far = 0;
        double sum = 0;
        // The centres of its 10 cm squares; the wall starts at x = 0.5, so they lie at x = 0.55 + 0.1 k.
        for (double x = 2.05; x < 12; x += 0.1) {
            for (double z = 0.45; z < 1.3; z += 0.1) {
                const int ul = static_cast<int>(std::lround(159.5 - kF * 1.5 / x));
                const int ur = static_cast<int>(std::lround(159.5 - kF * (1.5 + kB) / x));
                const int v = static_cast<int>(std::lround(119.5 + kF * (kH - z) / x));
                if (ur < 0 || v < 0 || v >= 240)
                    continue;
                QCOMPARE(frame.objectId.at<int>(v, ul), 1);
                const int diff = std::abs(frame.left.at<uchar>(v, ul) - frame.right.at<uchar>(v, ur));
                ++squares;
                sum += diff;
                unequal += diff > 2 ? 1 : 0;
                far += x > 6 ? 1 : 0;
            }
        }
        QVERIFY(squares > 500 && far > 100);
        QCOMPARE(unequal, 0);
        QVERIFY2(sum / squares < 0.3, qPrintable(QStringLiteral("mean difference %1").arg(sum / squares)));
    }

    // The right view is a ray cast of its own: it is exactly the left view of a camera standing
    // baseline_m to the right (plain surfaces, whose grey depends on nothing but the surface).
    void rightViewIsALeftViewFromTheRight()
    {
        Course course = testCourse(8);
        course.floorTexture = SurfaceTexture::Plain;
        for (int i = 0; i < 30; ++i) {
            const double a = deg(i * 12.0), r = 1.0 + (i % 5) * 0.7;
            course.objects.push_back(i % 3 == 0 ? box(r * std::cos(a), r * std::sin(a), 0.3, 0.2, 0.5 + 0.1 * (i % 4), i * 17.0, SurfaceTexture::Plain)
                                                : cylinder(r * std::cos(a), r * std::sin(a), 0.04, 0.9, SurfaceTexture::Plain));
        }
        course.objects.push_back(wall(-4, 2.5, 6, 3.0, 1.0, SurfaceTexture::Plain));
        const CourseRenderer renderer(course);
        for (const double heading : {0.0, 75.0, -140.0}) {
            const Pose2 pose{0.1, -0.2, heading};
            const double ps = deg(heading);
            const Pose2 shifted{pose.x + kB * std::sin(ps), pose.y - kB * std::cos(ps), heading};
            const RenderedFrame a = renderer.render(pose), b = renderer.render(shifted);
            QVERIFY2(identical(a.right, b.left), qPrintable(QStringLiteral("heading %1: %2 pixels differ").arg(heading).arg(cv::countNonZero(a.right != b.left))));
            QVERIFY(!identical(a.left, a.right));
        }
    }

    void deterministic()
    {
        Course course = testCourse(6);
        course.objects = {box(2.5, 0.3, 0.6, 0.6, 0.8, 20), cylinder(3.5, -0.8, 0.2, 1.0, SurfaceTexture::Checker),
                          wall(-1, 1.5, 8, 1.5, 1.2), wall(6, -3, 6, 3, 1.5, SurfaceTexture::Plain)};
        const CourseRenderer renderer(course);
        const Pose2 pose{0.2, 0.1, 5};
        const RenderedFrame a = renderer.render(pose);
        const int threads = cv::getNumThreads();
        cv::setNumThreads(1); // another split of the rows
        const RenderedFrame b = renderer.render(pose);
        cv::setNumThreads(threads);
        const RenderedFrame c = CourseRenderer(course).render(pose);
        for (const RenderedFrame *other : {&b, &c}) {
            QVERIFY(identical(a.left, other->left));
            QVERIFY(identical(a.right, other->right));
            QVERIFY(identical(a.disparity, other->disparity));
            QVERIFY(identical(a.objectId, other->objectId));
        }
        // Another seed: other greys, the same geometry.
        course.seed = 12;
        const RenderedFrame s = CourseRenderer(course).render(pose);
        QVERIFY(!identical(a.left, s.left));
        QVERIFY(!identical(a.right, s.right));
        QVERIFY(identical(a.disparity, s.disparity));
        QVERIFY(identical(a.objectId, s.objectId));
        // Another pose: another image.
        QVERIFY(!identical(a.left, renderer.render({0.25, 0.1, 5}).left));
    }

    // Frames are the caller's: a later render never writes into images still held, and reuses
    // the memory of those released.
    void heldFramesAreNeverOverwritten()
    {
        Course course = testCourse(4);
        course.objects = {box(2.0, 0.0, 0.5, 0.5, 0.8, 10), wall(-1, 1.5, 8, 1.5, 1.2)};
        const CourseRenderer renderer(course);
        std::vector<RenderedFrame> held;
        std::vector<RenderedFrame> copies;
        for (int i = 0; i < 8; ++i) { // more than the renderer keeps
            held.push_back(renderer.render({0.1 * i, 0, 3.0 * i}));
            const RenderedFrame &f = held.back();
            copies.push_back({f.left.clone(), f.right.clone(), f.disparity.clone(), f.objectId.clone()});
        }
        for (std::size_t i = 0; i < held.size(); ++i) {
            QVERIFY(identical(held[i].left, copies[i].left));
            QVERIFY(identical(held[i].right, copies[i].right));
            QVERIFY(identical(held[i].disparity, copies[i].disparity));
            QVERIFY(identical(held[i].objectId, copies[i].objectId));
        }
        // Only a frame's left image still held keeps that whole frame from reuse.
        const cv::Mat keptLeft = held[0].left;
        const uchar *released = held[1].left.data;
        held.clear();
        const RenderedFrame next = renderer.render({5, 0, 0});
        QVERIFY(next.left.data != keptLeft.data);
        QVERIFY(identical(keptLeft, copies[0].left));
        QCOMPARE(next.left.data, released);
        QVERIFY(identical(next.left, CourseRenderer(course).render({5, 0, 0}).left));
    }

    void sadMatchesANoiseWall_data()
    {
        QTest::addColumn<double>("distance");
        QTest::newRow("2 m, d = 15") << 2.0;
        QTest::newRow("1.2 m, d = 25") << 1.2;
        QTest::newRow("3.3 m, d = 9.1") << 3.3;
        // Far: only the octaves coarser than a pixel's footprint are drawn; finer ones would
        // alias into a different noise in each view.
        QTest::newRow("8 m, d = 3.75") << 8.0;
        QTest::newRow("12 m, d = 2.5") << 12.0;
    }

    // The project's SAD matcher with its defaults and a range that covers the scene finds the
    // wall's disparity: the noise texture is matchable.
    void sadMatchesANoiseWall()
    {
        QFETCH(double, distance);
        const Pose2 pose{0, 0, 0};
        const Course course = facingWall(distance, pose, SurfaceTexture::Noise, 40, 12); // fills the view
        const RenderedFrame frame = CourseRenderer(course).render(pose);
        MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
        p.range.numDisparities = 64;
        SadBlockMatcher matcher(p);
        const auto map = matcher.compute(frame.left, frame.right);
        QVERIFY2(map, map ? "" : map.error().c_str());

        // The wall's pixels a block's width away from its edges and from the image's borders,
        // and right of the columns the right camera cannot see.
        cv::Mat1b inner;
        cv::erode(frame.objectId == 1, inner, cv::Mat(), cv::Point(-1, -1), p.blockSize);
        const int left = static_cast<int>(std::ceil(kFB / distance)) + p.blockSize;
        int total = 0, matched = 0, right = 0;
        for (int v = p.blockSize; v < 240 - p.blockSize; ++v) {
            for (int u = left; u < 320 - p.blockSize; ++u) {
                if (!inner(v, u))
                    continue;
                ++total;
                const float d = map->pixels(v, u);
                if (std::isnan(d))
                    continue;
                ++matched;
                right += std::abs(d - frame.disparity.at<float>(v, u)) <= kMatchTolerance ? 1 : 0;
            }
        }
        QVERIFY(total > 5000);
        QVERIFY2(matched >= total * 9 / 10, qPrintable(QStringLiteral("%1 of %2 matched").arg(matched).arg(total)));
        QVERIFY2(right >= kMatchedRight * matched,
                 qPrintable(QStringLiteral("%1 of %2 matched right").arg(right).arg(matched)));
    }

    // A plain wall is textureless: the matcher leaves most of it unmatched or wrong.
    void plainWallDefeatsTheMatcher()
    {
        const Pose2 pose{0, 0, 0};
        const Course course = facingWall(2.0, pose, SurfaceTexture::Plain);
        const RenderedFrame frame = CourseRenderer(course).render(pose);
        MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
        p.range.numDisparities = 64;
        SadBlockMatcher matcher(p);
        const auto map = matcher.compute(frame.left, frame.right);
        QVERIFY(map);
        cv::Mat1b inner;
        cv::erode(frame.objectId == 1, inner, cv::Mat(), cv::Point(-1, -1), p.blockSize);
        int total = 0, right = 0;
        for (int v = 0; v < 240; ++v) {
            for (int u = 0; u < 320; ++u) {
                if (!inner(v, u))
                    continue;
                ++total;
                const float d = map->pixels(v, u);
                right += !std::isnan(d) && std::abs(d - frame.disparity.at<float>(v, u)) <= kMatchTolerance ? 1 : 0;
            }
        }
        QVERIFY(total > 5000);
        QVERIFY2(right < total / 2, qPrintable(QStringLiteral("%1 of %2 matched right").arg(right).arg(total)));
        // One grey over the whole face.
        double lo = 0, hi = 0;
        cv::minMaxLoc(frame.left, &lo, &hi, nullptr, nullptr, inner);
        QCOMPARE(lo, hi);
    }

    void calibration()
    {
        Course course = testCourse(7);
        course.source = "courses/garden.json";
        const StereoCalibration c = courseCalibration(course);
        QCOMPARE(c.focalLength(), kF);
        QVERIFY(std::abs(c.baseline() - kB) < 1e-12);
        QCOMPARE(c.principalPoint().x(), 159.5);
        QCOMPARE(c.principalPoint().y(), 119.5);
        QCOMPARE(c.imageSize, (ImageSize{320, 240}));
        QCOMPARE(c.source, std::string("courses/garden.json"));
        QVERIFY(c.checkFits({320, 240}));
        QVERIFY(!c.warp);
        QCOMPARE(c.D1.size(), Eigen::Index(0));
        // Z = f B / d, and Q reprojects the principal point at d to (0, 0, f B / d).
        QVERIFY(std::abs(c.depthOf(kFB / 2.5) - 2.5) < 1e-12);
        const Eigen::Vector3d p = c.reproject(159.5, 119.5, 12.0);
        QVERIFY((p - Eigen::Vector3d(0, 0, kFB / 12.0)).norm() < 1e-12);
        // A pixel 10 columns right of the centre at d = 15 lies B 10 / 15 m to the right.
        QVERIFY(std::abs(c.reproject(169.5, 119.5, 15.0).x() - kB * 10.0 / 15.0) < 1e-12);
        // cv::stereoRectify of the same ideal pair gives the same rectification.
        StereoCalibration viaOpenCv = c;
        viaOpenCv.computeRectification();
        QVERIFY2((viaOpenCv.P1 - c.P1).norm() < 1e-6, "P1");
        QVERIFY2((viaOpenCv.P2 - c.P2).norm() < 1e-6, "P2");
        QVERIFY2((viaOpenCv.Q - c.Q).norm() < 1e-6, "Q");
        QVERIFY2((viaOpenCv.R1 - c.R1).norm() < 1e-9 && (viaOpenCv.R2 - c.R2).norm() < 1e-9, "R1 R2");
    }
};

QTEST_GUILESS_MAIN(TestCourseRenderer)
#include "tst_courserenderer.moc"
