// The floor of SPEC 4b: the model's profile and mask, the fit of `--ground fit` on synthetic maps
// built from the floor's own formula (exact, with a wall, holes and noise, without any floor, out
// of its bounds), and the tracker that smooths the fits over frames.
#include "core/decision/GroundFit.h"

#include <QTest>

#include <cmath>
#include <limits>

using namespace stereoavoid;

Q_DECLARE_METATYPE(stereoavoid::CameraMount)
Q_DECLARE_METATYPE(stereoavoid::DisparityMap)

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// A small robot's camera at 320x240 (the simulated course open-floor-pitched): f 250 px, B 12 cm.
const FloorGeometry kGeometry{250.0, 0.12, 119.5};
const CameraMount kTruth{0.30, 25.0};
constexpr int kWidth = 320, kHeight = 240;
constexpr double kTolerance = 3.0;

// What "recovered" means on these maps, named: on the exact floor the line is the floor's to
// rounding; with a wall, holes and 0.3 px noise, within a percent and a few tenths of a degree.
constexpr double kExactHeightShare = 0.002, kExactPitchDeg = 0.05;
constexpr double kNoisyHeightShare = 0.01, kNoisyPitchDeg = 0.3;

// The floor of `mount` on every row that sees it; the sky (valid, d = 0) above its horizon.
DisparityMap floorMap(const CameraMount &mount, const FloorGeometry &g = kGeometry, int width = kWidth,
                      int height = kHeight)
{
    DisparityMap map;
    map.pixels = cv::Mat1f(height, width);
    for (int v = 0; v < height; ++v)
        map.pixels.row(v).setTo(std::max(0.0, floorDisparity(g, mount, v)));
    return map;
}

// A fronto-parallel wall whose foot is on `footRow`: above it, every pixel of the columns
// [x0, x1) is at the floor's disparity of that row (a vertical segment in v-disparity).
void addWall(DisparityMap &map, const CameraMount &mount, int footRow, int x0, int x1)
{
    const float d = static_cast<float>(floorDisparity(kGeometry, mount, footRow));
    map.pixels(cv::Range(0, footRow), cv::Range(x0, x1)).setTo(d);
}

// Holes (NaN) on a share of the pixels and Gaussian noise on the others, seeded.
void addHolesAndNoise(DisparityMap &map, double holeShare, double sigma)
{
    cv::RNG rng(7);
    for (int v = 0; v < map.height(); ++v) {
        for (int u = 0; u < map.width(); ++u) {
            float &d = map.pixels(v, u);
            if (rng.uniform(0.0, 1.0) < holeShare)
                d = kNaN;
            else if (d > 0.0f)
                d += static_cast<float>(rng.gaussian(sigma));
        }
    }
}

CameraMount offBy(const CameraMount &m, double heightShare, double pitchDeg)
{
    return {m.heightM * (1.0 + heightShare), m.pitchDeg + pitchDeg};
}

GroundFit fitted(const CameraMount &mount)
{
    GroundFit fit;
    fit.mount = mount;
    fit.fitted = true;
    return fit;
}

} // namespace

class TestGroundFit : public QObject
{
    Q_OBJECT

private slots:
    // --- the model ---

    void profileIsNaNAboveTheHorizon()
    {
        const CameraMount level{0.25, 0.0};
        const FloorGeometry g{100.0, 0.125, 100.0}; // B / h = 0.5 exactly
        const FloorProfile p = floorProfile(g, level, 200, 3.0);
        QCOMPARE(p.disparity.size(), std::size_t(200));
        QVERIFY(std::isnan(p.disparity[0]));
        QVERIFY(std::isnan(p.disparity[100])); // the horizon row itself: d = 0 sees no floor
        QCOMPARE(p.disparity[101], 0.5f);
        QCOMPARE(p.disparity[140], 20.0f);
        // No floor at all without a mount.
        QVERIFY(floorProfile(g, CameraMount{0.0, 0.0}, 200, 3.0).empty());
    }

    void toleranceIsInclusive()
    {
        const FloorProfile p = floorProfile(FloorGeometry{100.0, 0.125, 100.0}, CameraMount{0.25, 0.0}, 200, 3.0);
        QVERIFY(p.isFloor(140, 23.0f));
        QVERIFY(p.isFloor(140, 17.0f));
        QVERIFY(!p.isFloor(140, 23.01f));
        QVERIFY(!p.isFloor(140, 16.99f));
        QVERIFY(!p.isFloor(140, kNaN));
        QVERIFY(!p.isFloor(50, 0.0f)); // above the horizon nothing is floor, not even the sky
        QVERIFY(!p.isFloor(-1, 20.0f));
        QVERIFY(!p.isFloor(200, 20.0f));
    }

    void blindColumnsAreNeverFloor()
    {
        const FloorGeometry g{100.0, 0.125, 100.0};
        const CameraMount level{0.25, 0.0};
        DisparityMap map = floorMap(level, g, 60, 200);
        map.blindColumns = 10;
        map.pixels(150, 30) = kNaN;
        const cv::Mat1b mask = floorMask(map, floorProfile(g, level, 200, 3.0));
        QCOMPARE(cv::countNonZero(mask.colRange(0, 10)), 0);
        QCOMPARE(mask(150, 30), uchar(0));
        QCOMPARE(mask(150, 31), uchar(255));
        QCOMPARE(cv::countNonZero(mask.rowRange(0, 101)), 0); // at and above the horizon
        QCOMPARE(cv::countNonZero(mask.rowRange(101, 200)), 99 * 50 - 1);
    }

    // --- the fit ---

    void recoversTheExactFloor_data()
    {
        QTest::addColumn<CameraMount>("start");
        QTest::newRow("start 20 % high, 10 degrees down") << offBy(kTruth, 0.2, 10);
        QTest::newRow("start 20 % low, 10 degrees up") << offBy(kTruth, -0.2, -10);
        QTest::newRow("start 20 % high, 10 degrees up") << offBy(kTruth, 0.2, -10);
        QTest::newRow("start 20 % low, 10 degrees down") << offBy(kTruth, -0.2, 10);
    }

    // The given mount (and the bounds around it) is the wrong start itself.
    void recoversTheExactFloor()
    {
        QFETCH(CameraMount, start);
        const GroundFit fit = fitGround(floorMap(kTruth), kGeometry, start, start, kTolerance);
        QVERIFY(fit.fitted);
        QVERIFY2(std::abs(fit.mount.heightM / kTruth.heightM - 1) < kExactHeightShare,
                 qPrintable(QString::number(fit.mount.heightM)));
        QVERIFY2(std::abs(fit.mount.pitchDeg - kTruth.pitchDeg) < kExactPitchDeg,
                 qPrintable(QString::number(fit.mount.pitchDeg)));
        // Every row below the horizon whose floor lies above the sky's band holds floor.
        QVERIFY2(fit.rows > kHeight * 9 / 10, qPrintable(QString::number(fit.rows)));
        QVERIFY(fit.inliers > kWidth * fit.rows * 99 / 100);
    }

    void recoversTheFloorDespiteAWallHolesAndNoise_data()
    {
        QTest::addColumn<CameraMount>("start");
        QTest::addColumn<int>("wallColumns");
        QTest::newRow("wall across the upper half, start high and down") << offBy(kTruth, 0.2, 10) << kWidth;
        QTest::newRow("wall across the upper half, start low and up") << offBy(kTruth, -0.2, -10) << kWidth;
        QTest::newRow("wall over the left two thirds, start low and down") << offBy(kTruth, -0.2, 10) << kWidth * 2 / 3;
    }

    void recoversTheFloorDespiteAWallHolesAndNoise()
    {
        QFETCH(CameraMount, start);
        QFETCH(int, wallColumns);
        DisparityMap map = floorMap(kTruth);
        addWall(map, kTruth, kHeight / 2, 0, wallColumns);
        addHolesAndNoise(map, 0.3, 0.3);
        const GroundFit fit = fitGround(map, kGeometry, start, start, kTolerance);
        QVERIFY(fit.fitted);
        QVERIFY2(std::abs(fit.mount.heightM / kTruth.heightM - 1) < kNoisyHeightShare,
                 qPrintable(QString::number(fit.mount.heightM)));
        QVERIFY2(std::abs(fit.mount.pitchDeg - kTruth.pitchDeg) < kNoisyPitchDeg,
                 qPrintable(QString::number(fit.mount.pitchDeg)));
    }

    // The sky (d = 0, valid) fills the rows above a horizon inside the image: it must not drag the
    // floor's horizon up into it.
    void theSkyDoesNotPullTheFloor()
    {
        const CameraMount shallow{0.30, 5.0};
        DisparityMap map = floorMap(shallow);
        addHolesAndNoise(map, 0.2, 0.3);
        const CameraMount start = offBy(shallow, 0.2, 10);
        const GroundFit fit = fitGround(map, kGeometry, start, start, kTolerance);
        QVERIFY(fit.fitted);
        QVERIFY2(std::abs(fit.mount.heightM / shallow.heightM - 1) < kNoisyHeightShare,
                 qPrintable(QString::number(fit.mount.heightM)));
        QVERIFY2(std::abs(fit.mount.pitchDeg - shallow.pitchDeg) < kNoisyPitchDeg,
                 qPrintable(QString::number(fit.mount.pitchDeg)));
    }

    // A corridor: two tall walls along the way at +-X beside a camera at height h. A wall's pixel in
    // column u is at d = B |u - cx| / X whatever its row, and a ray sees the wall or the floor,
    // whichever is nearer: d = max(d_floor(v), B |u - cx| / X). On every row the walls spread over
    // all the disparities above the floor's, and a textureless floor leaves few pixels on its
    // line: nothing is ever seen through the floor, so a line above it has both the floor and
    // much of the walls below it.
    void corridorWallsDoNotPullASparseFloor_data()
    {
        QTest::addColumn<double>("halfWidth");
        QTest::addColumn<double>("floorHoles");
        QTest::newRow("1 m wide, 80 % of the floor unmatched") << 0.5 << 0.8;
        QTest::newRow("0.6 m wide, 70 % of the floor unmatched") << 0.3 << 0.7;
    }

    void corridorWallsDoNotPullASparseFloor()
    {
        QFETCH(double, halfWidth);
        QFETCH(double, floorHoles);
        const double cx = kWidth / 2.0 - 0.5;
        DisparityMap map = floorMap(kTruth);
        cv::RNG rng(3);
        for (int v = 0; v < kHeight; ++v) {
            for (int u = 0; u < kWidth; ++u) {
                const float wall = static_cast<float>(kGeometry.baselineM * std::abs(u - cx) / halfWidth);
                float &d = map.pixels(v, u);
                if (wall > d)
                    d = wall;
                else if (rng.uniform(0.0, 1.0) < floorHoles)
                    d = kNaN;
            }
        }
        addHolesAndNoise(map, 0.0, 0.3);
        const CameraMount start = offBy(kTruth, 0.2, 10);
        const GroundFit fit = fitGround(map, kGeometry, start, start, kTolerance);
        QVERIFY(fit.fitted);
        QVERIFY2(std::abs(fit.mount.heightM / kTruth.heightM - 1) < kNoisyHeightShare,
                 qPrintable(QString::number(fit.mount.heightM)));
        QVERIFY2(std::abs(fit.mount.pitchDeg - kTruth.pitchDeg) < kNoisyPitchDeg,
                 qPrintable(QString::number(fit.mount.pitchDeg)));
    }

    // Only what the matcher searched counts: a floor hidden in the blind band is not seen.
    void blindColumnsAreIgnored()
    {
        DisparityMap map = floorMap(offBy(kTruth, 0.1, 3)); // a floor in the blind band only ...
        const DisparityMap seen = floorMap(kTruth);         // ... and the true one right of it
        seen.pixels.colRange(200, kWidth).copyTo(map.pixels.colRange(200, kWidth));
        map.blindColumns = 200;
        const GroundFit fit = fitGround(map, kGeometry, kTruth, kTruth, kTolerance);
        QVERIFY(fit.fitted);
        QVERIFY(std::abs(fit.mount.heightM / kTruth.heightM - 1) < kExactHeightShare);
        QVERIFY(fit.inliers <= std::int64_t(120) * fit.rows);
    }

    void failsWithoutAFloor_data()
    {
        QTest::addColumn<DisparityMap>("map");
        DisparityMap wall;
        wall.pixels = cv::Mat1f(kHeight, kWidth, 20.0f);
        QTest::newRow("a wall fills the view") << wall;
        DisparityMap noisyWall = wall;
        noisyWall.pixels = wall.pixels.clone();
        addHolesAndNoise(noisyWall, 0.3, 0.3);
        QTest::newRow("a wall with holes and noise") << noisyWall;
        DisparityMap nothing;
        nothing.pixels = cv::Mat1f(kHeight, kWidth, kNaN);
        QTest::newRow("nothing matched") << nothing;
        DisparityMap sky;
        sky.pixels = cv::Mat1f(kHeight, kWidth, 0.0f);
        QTest::newRow("only sky") << sky;
        DisparityMap sliver = floorMap(kTruth);
        sliver.pixels.rowRange(0, kHeight - 10).setTo(kNaN);
        QTest::newRow("the floor on the last 10 rows only") << sliver;
        DisparityMap blind = floorMap(kTruth);
        blind.blindColumns = kWidth;
        QTest::newRow("all blind") << blind;
        QTest::newRow("empty map") << DisparityMap{};
    }

    void failsWithoutAFloor()
    {
        QFETCH(DisparityMap, map);
        const CameraMount start = offBy(kTruth, 0.2, 10);
        const GroundFit fit = fitGround(map, kGeometry, start, kTruth, kTolerance);
        QVERIFY(!fit.fitted);
        QCOMPARE(fit.mount, kTruth); // the given mount, not the start
    }

    void failsOutsideTheBounds_data()
    {
        QTest::addColumn<CameraMount>("given");
        QTest::addColumn<double>("heightRatio");
        QTest::addColumn<double>("pitchBound");
        // The floor is at 0.30 m, 25 degrees.
        QTest::newRow("given 20 degrees too shallow, +-15 allowed") << CameraMount{0.30, 5.0} << 1.5 << 15.0;
        QTest::newRow("given 20 degrees too steep, +-15 allowed") << CameraMount{0.30, 45.0} << 1.5 << 15.0;
        QTest::newRow("given twice as high, 1.5 allowed") << CameraMount{0.60, 25.0} << 1.5 << 15.0;
        QTest::newRow("given half as high, 1.5 allowed") << CameraMount{0.15, 25.0} << 1.5 << 15.0;
        QTest::newRow("given 10 % high, 1.05 allowed") << CameraMount{0.33, 25.0} << 1.05 << 15.0;
    }

    void failsOutsideTheBounds()
    {
        QFETCH(CameraMount, given);
        QFETCH(double, heightRatio);
        QFETCH(double, pitchBound);
        DisparityMap map = floorMap(kTruth);
        addHolesAndNoise(map, 0.2, 0.3);
        const GroundFit fit = fitGround(map, kGeometry, given, given, kTolerance, {heightRatio, pitchBound});
        QVERIFY(!fit.fitted);
        QCOMPARE(fit.mount, given);
        // The same floor within looser bounds is found: the bounds alone refused it.
        const GroundFit loose = fitGround(map, kGeometry, given, given, kTolerance, {2.5, 25.0});
        QVERIFY(loose.fitted);
        QVERIFY(std::abs(loose.mount.heightM / kTruth.heightM - 1) < kNoisyHeightShare);
    }

    // --- the tracker ---

    void trackerFallsBackToTheGivenMountAndKeepsItsEstimate()
    {
        GroundTracker tracker;
        const CameraMount given{0.40, 10.0};
        QCOMPARE(tracker.update(GroundFit{given, false, 0, 0}, given), given);
        QVERIFY(!tracker.estimate());
        QCOMPARE(tracker.update(fitted(kTruth), given), kTruth); // the first fit seeds the estimate
        QCOMPARE(*tracker.estimate(), kTruth);
        GroundFit failed;
        failed.mount = given;
        QCOMPARE(tracker.update(failed, given), given);
        QCOMPARE(*tracker.estimate(), kTruth);
        tracker.reset();
        QVERIFY(!tracker.estimate());
    }

    void oneOutlierBarelyMovesTheEstimate()
    {
        GroundTracker tracker;
        const CameraMount given{0.40, 10.0};
        for (int i = 0; i < 5; ++i)
            tracker.update(fitted(kTruth), given);
        const CameraMount after = tracker.update(fitted({0.60, 45.0}), given); // a wall taken for the floor
        QVERIFY2(std::abs(after.heightM / kTruth.heightM - 1) < 0.02, qPrintable(QString::number(after.heightM)));
        QVERIFY2(std::abs(after.pitchDeg - kTruth.pitchDeg) < 0.5, qPrintable(QString::number(after.pitchDeg)));
        QVERIFY(after.heightM > kTruth.heightM); // it did take the fit in, a little
        for (int i = 0; i < 10; ++i)
            tracker.update(fitted(kTruth), given);
        QVERIFY(std::abs(tracker.estimate()->heightM / kTruth.heightM - 1) < 0.002);
    }

    // A lasting change (the robot on a ramp, a wrong first fit) is followed.
    void trackerFollowsALastingChange()
    {
        GroundTracker tracker;
        const CameraMount given{0.40, 10.0};
        tracker.update(fitted(kTruth), given);
        const CameraMount tilted{0.33, 28.0};
        for (int i = 0; i < 30; ++i)
            tracker.update(fitted(tilted), given);
        QVERIFY(std::abs(tracker.estimate()->heightM / tilted.heightM - 1) < 0.005);
        QVERIFY(std::abs(tracker.estimate()->pitchDeg - tilted.pitchDeg) < 0.05);
    }

    // Noisy fits average out.
    void trackerSmoothsNoise()
    {
        GroundTracker tracker;
        const CameraMount given{0.40, 10.0};
        for (int i = 0; i < 20; ++i) {
            const double wobble = i % 2 == 0 ? 1.0 : -1.0; // every fit 3 % and 1 degree off
            tracker.update(fitted(offBy(kTruth, 0.03 * wobble, 1.0 * wobble)), given);
        }
        QVERIFY(std::abs(tracker.estimate()->heightM / kTruth.heightM - 1) < 0.015);
        QVERIFY(std::abs(tracker.estimate()->pitchDeg - kTruth.pitchDeg) < 0.5);
    }
};

QTEST_APPLESS_MAIN(TestGroundFit)
#include "tst_groundfit.moc"
