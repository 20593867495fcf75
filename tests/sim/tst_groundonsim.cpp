// The floor of SPEC 4b on simulated courses (SPEC 4c): `--ground model` on the exact ground truth
// labels the floor and little else; `--ground fit` on the project's SAD matcher's maps, smoothed
// over 10 frames of the robot driving forward, recovers the camera's mount from wrong starts.
#include "core/decision/GroundFit.h"
#include "core/sim/CourseRenderer.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <QTest>

#include <cmath>
#include <map>
#include <string>
#include <vector>

using namespace stereoavoid;

namespace {

constexpr double kTolerance = 3.0; // px, the default --ground-tolerance
// An object nearer than 3 m at 320x240 (f B = 30 px m).
constexpr float kNearDisparity = 10.0f;
constexpr int kFrames = 10;        // SPEC 4b: the accuracy of the smoothed estimate after 10 frames
// SPEC 4b's accuracy asked of the fit.
constexpr double kHeightShare = 0.10;
constexpr double kPitchDeg = 2.0;

const char *const kCourses[] = {"open-floor-pitched", "low-obstacles-pitched"};

struct CourseFrames {
    Course course;
    FloorGeometry geometry;
    std::vector<RenderedFrame> frames; // the robot driving forward, one decision tick apart
    std::vector<DisparityMap> sad;     // the project's SAD matcher on each pair
};

} // namespace

class TestGroundOnSim : public QObject
{
    Q_OBJECT

    std::map<std::string, CourseFrames> m_courses;

private slots:
    void initTestCase()
    {
        for (const char *name : kCourses) {
            const auto course = readCourseFile(std::string(STEREOAVOID_TESTS_DATA "/courses/") + name + ".json");
            QVERIFY2(course, course ? "" : course.error().c_str());
            CourseFrames c;
            c.course = *course;
            const StereoCalibration calibration = courseCalibration(c.course);
            c.geometry = floorGeometryOf(calibration, {c.course.camera.width, c.course.camera.height});
            const CourseRenderer renderer(c.course);
            MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
            p.range.numDisparities = 128; // the nearest floor at 320x240 is at 86 px
            SadBlockMatcher matcher(p);
            const double step = c.course.robot.speedMps / c.course.robot.rateHz;
            for (int i = 0; i < kFrames; ++i) {
                Pose2 pose = c.course.start;
                pose.x += i * step;
                RenderedFrame frame = renderer.render(pose);
                auto map = matcher.compute(frame.left, frame.right);
                QVERIFY2(map, map ? "" : map.error().c_str());
                // Own copies: the renderer reuses a frame's memory once its copies are released.
                frame.left = frame.left.clone();
                frame.right = frame.right.clone();
                frame.disparity = frame.disparity.clone();
                frame.objectId = frame.objectId.clone();
                c.frames.push_back(frame);
                c.sad.push_back(*map);
            }
            m_courses.emplace(name, std::move(c));
        }
    }

    void modelLabelsTheFloorOfTheGroundTruth_data()
    {
        QTest::addColumn<QString>("course");
        QTest::addColumn<double>("imageShare");
        QTest::addColumn<double>("nearShare");
        // Measured over the 10 frames, the other pixels (objects and sky) labelled floor: at most
        // 3.7 % of the image on the open floor (the foot of the far wall, at d = 5 px, where the
        // tolerance spans 3.75 to 15 m) and 3.9 % among the low obstacles, where 11-14 % of the
        // objects' pixels nearer than 3 m (d >= 10 px) are: the lowest 8 rows of each face, which
        // stand within 3 px of the floor behind them. Asserted with a margin.
        QTest::newRow("open floor") << QStringLiteral("open-floor-pitched") << 0.05 << 0.2;
        QTest::newRow("low obstacles") << QStringLiteral("low-obstacles-pitched") << 0.05 << 0.2;
    }

    // Every floor pixel of the exact ground truth is floor; an object's pixel is floor only where
    // its disparity is within the tolerance of the floor's on its row (the feet of walls and
    // boxes), and those are few.
    void modelLabelsTheFloorOfTheGroundTruth()
    {
        QFETCH(QString, course);
        QFETCH(double, imageShare);
        QFETCH(double, nearShare);
        const CourseFrames &c = m_courses.at(course.toStdString());
        for (const RenderedFrame &frame : c.frames) {
            DisparityMap truth;
            truth.pixels = frame.disparity;
            const FloorProfile floor = floorProfile(c.geometry, mountOf(c.course.camera), truth.height(), kTolerance);
            const cv::Mat1b mask = floorMask(truth, floor);
            int floorPixels = 0, othersLabelled = 0, near = 0, nearLabelled = 0;
            for (int v = 0; v < truth.height(); ++v) {
                for (int u = 0; u < truth.width(); ++u) {
                    const float d = truth.pixels(v, u);
                    const bool labelled = mask(v, u) != 0;
                    if (frame.objectId.at<int>(v, u) == kFloorId && d > 0.0f) {
                        ++floorPixels;
                        QVERIFY2(labelled, qPrintable(QStringLiteral("floor pixel (%1, %2) at d = %3 not labelled")
                                                          .arg(u).arg(v).arg(d)));
                        continue;
                    }
                    near += d >= kNearDisparity ? 1 : 0;
                    if (!labelled)
                        continue;
                    ++othersLabelled;
                    nearLabelled += d >= kNearDisparity ? 1 : 0;
                    const double dFloor = floorDisparity(c.geometry, mountOf(c.course.camera), v);
                    QVERIFY2(std::abs(d - dFloor) <= kTolerance + 1e-4,
                             qPrintable(QStringLiteral("pixel (%1, %2) at d = %3 labelled floor, floor at %4")
                                            .arg(u).arg(v).arg(d).arg(dFloor)));
                }
            }
            QVERIFY(floorPixels > truth.width() * truth.height() / 2);
            QVERIFY2(othersLabelled <= imageShare * static_cast<double>(truth.pixels.total()),
                     qPrintable(QStringLiteral("%1 other pixels labelled floor").arg(othersLabelled)));
            QVERIFY2(nearLabelled <= nearShare * near,
                     qPrintable(QStringLiteral("%1 of %2 near object pixels labelled floor").arg(nearLabelled).arg(near)));
        }
    }

    void fitRecoversTheMountOnSadMaps_data()
    {
        QTest::addColumn<QString>("course");
        QTest::addColumn<double>("heightShare");
        QTest::addColumn<double>("pitchDeg");
        for (const char *name : kCourses) {
            const QString course = QString::fromLatin1(name);
            const QByteArray prefix = QByteArray(name) + ", start ";
            QTest::newRow(prefix + "20 % high, 10 degrees down") << course << 0.2 << 10.0;
            QTest::newRow(prefix + "20 % low, 10 degrees up") << course << -0.2 << -10.0;
            QTest::newRow(prefix + "20 % high, 10 degrees up") << course << 0.2 << -10.0;
            QTest::newRow(prefix + "20 % low, 10 degrees down") << course << -0.2 << 10.0;
        }
    }

    // The operator gave a mount 20 % and 10 degrees off (the bounds are around it); frame after
    // frame the fit starts from the tracker's estimate, and after 10 frames the estimate is the
    // course's camera within SPEC 4b's accuracy.
    void fitRecoversTheMountOnSadMaps()
    {
        QFETCH(QString, course);
        QFETCH(double, heightShare);
        QFETCH(double, pitchDeg);
        const CourseFrames &c = m_courses.at(course.toStdString());
        const CameraMount truth = mountOf(c.course.camera);
        const CameraMount given{truth.heightM * (1.0 + heightShare), truth.pitchDeg + pitchDeg};
        GroundTracker tracker;
        int fittedFrames = 0;
        CameraMount used;
        for (const DisparityMap &map : c.sad) {
            const GroundFit fit = fitGround(map, c.geometry, tracker.estimate().value_or(given), given, kTolerance);
            fittedFrames += fit.fitted ? 1 : 0;
            used = tracker.update(fit, given);
        }
        QVERIFY2(fittedFrames == kFrames, qPrintable(QStringLiteral("%1 of %2 fitted").arg(fittedFrames).arg(kFrames)));
        QVERIFY(tracker.estimate());
        QCOMPARE(used, *tracker.estimate());
        const QString where = QStringLiteral("h %1 m, pitch %2").arg(used.heightM).arg(used.pitchDeg);
        QVERIFY2(std::abs(used.heightM / truth.heightM - 1.0) < kHeightShare, qPrintable(where));
        QVERIFY2(std::abs(used.pitchDeg - truth.pitchDeg) < kPitchDeg, qPrintable(where));
    }
};

QTEST_APPLESS_MAIN(TestGroundOnSim)
#include "tst_groundonsim.moc"
