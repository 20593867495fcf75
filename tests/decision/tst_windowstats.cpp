// Window statistics (SPEC section 3) on synthetic maps and on a real ground-truth map.
#include "core/decision/Decision.h"
#include "core/disparity/DisparityReader.h"
#include "core/decision/WindowStats.h"

#include <QTest>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <limits>

using namespace stereoavoid;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

DisparityMap uniformMap(int width, int height, float value)
{
    DisparityMap map;
    map.pixels = cv::Mat1f(height, width, value);
    return map;
}

// Fills window `k` of `map` so that its first `aboveCount` pixels (row-major inside the window)
// hold `high` and the rest hold the value that gives the whole window the mean `mean`.
void fillWindow(DisparityMap &map, int k, long long aboveCount, float high, double mean)
{
    const auto windows = windowColumns(map.width());
    const WindowStats &w = windows[k];
    const long long n = static_cast<long long>(w.width) * map.height();
    const double rest = n > aboveCount
        ? (mean * double(n) - double(high) * double(aboveCount)) / double(n - aboveCount)
        : 0.0;
    long long i = 0;
    for (int y = 0; y < map.height(); ++y) {
        for (int x = w.x; x < w.x + w.width; ++x, ++i)
            map.pixels(y, x) = i < aboveCount ? high : static_cast<float>(rest);
    }
}

// A straightforward computation, kept apart from the optimised one on purpose.
struct PlainWindow {
    long long n = 0, v = 0, a = 0;
    double s = 0.0;
};

PlainWindow plainStats(const cv::Mat &stored, double scale, double invalidValue, double t, int x0, int x1, int y0, int y1)
{
    PlainWindow w;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            ++w.n;
            const double raw = stored.at<uchar>(y, x);
            if (raw == invalidValue)
                continue;
            const double d = raw / scale;
            ++w.v;
            w.s += d;
            if (d > t)
                ++w.a;
        }
    }
    return w;
}

} // namespace

class TestWindowStats : public QObject
{
    Q_OBJECT

private slots:
    void columns_data()
    {
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("leftWidth");
        QTest::addColumn<int>("centerX");
        QTest::addColumn<int>("centerWidth");
        QTest::addColumn<int>("rightX");
        QTest::addColumn<int>("rightWidth");
        QTest::newRow("3 px: one column each") << 3 << 1 << 1 << 1 << 2 << 1;
        QTest::newRow("4 px: the right window takes the extra column") << 4 << 1 << 1 << 1 << 2 << 2;
        QTest::newRow("5 px: floor(5/3)=1, floor(10/3)=3") << 5 << 1 << 1 << 2 << 3 << 2;
        QTest::newRow("7 px: floor(7/3)=2, floor(14/3)=4") << 7 << 2 << 2 << 2 << 4 << 3;
        QTest::newRow("640 px (Bumblebee2): 213 / 213 / 214") << 640 << 213 << 213 << 213 << 426 << 214;
        QTest::newRow("1024 px: 341 / 341 / 342") << 1024 << 341 << 341 << 341 << 682 << 342;
        QTest::newRow("1241 px (KITTI): 413 / 414 / 414") << 1241 << 413 << 413 << 414 << 827 << 414;
        QTest::newRow("450 px (Teddy): 150 each") << 450 << 150 << 150 << 150 << 300 << 150;
    }

    void columns()
    {
        QFETCH(int, width);
        const auto w = windowColumns(width);
        QCOMPARE(w[LeftWindow].x, 0);
        QTEST(w[LeftWindow].width, "leftWidth");
        QTEST(w[CenterWindow].x, "centerX");
        QTEST(w[CenterWindow].width, "centerWidth");
        QTEST(w[RightWindow].x, "rightX");
        QTEST(w[RightWindow].width, "rightWidth");
        QCOMPARE(w[RightWindow].x + w[RightWindow].width, width);
    }

    void everyPixelCountedOnce()
    {
        for (int width : {3, 4, 5, 7, 11, 100, 641, 642}) {
            const DisparityMap map = uniformMap(width, 5, 10.0f);
            const FrameStats s = computeWindowStats(map, 5.0, Band{});
            long long n = 0, v = 0, a = 0;
            double sum = 0;
            for (const WindowStats &w : s.windows) {
                n += w.pixels;
                v += w.valid;
                a += w.above;
                sum += w.sum;
            }
            QCOMPARE(n, 5LL * width);
            QCOMPARE(v, n);
            QCOMPARE(a, n);
            QCOMPARE(sum, 50.0 * width);
        }
    }

    void paperFigures_data()
    {
        QTest::addColumn<QList<double>>("means");
        QTest::addColumn<QList<qlonglong>>("aboveCounts");
        QTest::addColumn<QString>("mean");
        QTest::addColumn<QString>("threshold");
        QTest::addColumn<QString>("multi");
        // 238 columns x 260 rows = 61,880 pixels per window, as the paper's center window.
        QTest::newRow("figure 3: corridor, right is clearest by mean")
            << QList<double>{78.7, 79.2, 44.5} << QList<qlonglong>{0, 0, 0} << "right" << "forward" << "forward";
        // The paper gives no side counts for figure 4; with none above T, multi takes the left.
        QTest::newRow("figure 4: 10,037 center pixels above T, below 20 % of 61,880")
            << QList<double>{66.8, 80.2, 61.5} << QList<qlonglong>{0, 10037, 0} << "right" << "forward" << "left";
        QTest::newRow("figure 5: bushes, every window blocked")
            << QList<double>{143.1, 165.8, 128.9} << QList<qlonglong>{61880, 54493, 61880} << "right" << "right"
            << "rotate";
    }

    void paperFigures()
    {
        QFETCH(QList<double>, means);
        QFETCH(QList<qlonglong>, aboveCounts);
        DisparityMap map = uniformMap(3 * 238, 260, 0.0f);
        for (int k = 0; k < kWindowCount; ++k) {
            const float high = means[k] > 120.0 ? static_cast<float>(std::max(means[k], 180.0)) : 130.0f;
            fillWindow(map, k, aboveCounts[k], aboveCounts[k] == 61880 ? static_cast<float>(means[k]) : high, means[k]);
        }
        const FrameDecision d = evaluate(map, DecisionParameters{});
        for (int k = 0; k < kWindowCount; ++k) {
            QCOMPARE(d.stats.windows[k].pixels, 61880LL);
            QCOMPARE(d.stats.windows[k].above, aboveCounts[k]);
            QVERIFY2(std::abs(d.summaries[k].mean - means[k]) < 1e-3,
                     qPrintable(QStringLiteral("window %1 mean %2").arg(k).arg(d.summaries[k].mean)));
        }
        QTEST(QString::fromLatin1(toString(d.decisions.mean).data()), "mean");
        QTEST(QString::fromLatin1(toString(d.decisions.threshold).data()), "threshold");
        QTEST(QString::fromLatin1(toString(d.decisions.multi).data()), "multi");
        QVERIFY(d.suggestion == d.decisions.multi); // multi is the default method
    }

    void strictlyAboveThreshold_data()
    {
        QTest::addColumn<float>("value");
        QTest::addColumn<double>("threshold");
        QTest::addColumn<bool>("above");
        QTest::newRow("equal to T is not above") << 120.0f << 120.0 << false;
        QTest::newRow("just over T") << std::nextafter(120.0f, 200.0f) << 120.0 << true;
        QTest::newRow("just under T") << std::nextafter(120.0f, 0.0f) << 120.0 << false;
        QTest::newRow("T not a float: value rounded below T") << 40.1f << 40.1000001 << false;
        QTest::newRow("T not a float: value just above T") << 40.1f << 40.09999 << true;
        QTest::newRow("T = 0 and d = 0 is not above") << 0.0f << 0.0 << false;
    }

    void strictlyAboveThreshold()
    {
        QFETCH(float, value);
        QFETCH(double, threshold);
        QFETCH(bool, above);
        const FrameStats s = computeWindowStats(uniformMap(9, 2, value), threshold, Band{});
        for (const WindowStats &w : s.windows)
            QCOMPARE(w.above, above ? w.pixels : 0LL);
    }

    void invalidPolicies_data()
    {
        QTest::addColumn<int>("policy");
        QTest::addColumn<double>("mean");
        QTest::addColumn<double>("fraction");
        // One window of 4 pixels: 130, 10, NaN, NaN with T = 120 and dmax = 255.
        QTest::newRow("zero: invalid counts as 0, of N") << int(InvalidPolicy::Zero) << 140.0 / 4 << 1.0 / 4;
        QTest::newRow("exclude: left out, of V") << int(InvalidPolicy::Exclude) << 140.0 / 2 << 1.0 / 2;
        QTest::newRow("obstacle: invalid is dmax and above T") << int(InvalidPolicy::Obstacle)
                                                               << (140.0 + 2 * 255.0) / 4 << 3.0 / 4;
    }

    void invalidPolicies()
    {
        QFETCH(int, policy);
        DisparityMap map = uniformMap(3, 4, 50.0f);
        map.pixels(0, 0) = 130.0f;
        map.pixels(1, 0) = 10.0f;
        map.pixels(2, 0) = kNaN;
        map.pixels(3, 0) = kNaN;
        const FrameStats s = computeWindowStats(map, 120.0, Band{});
        const WindowStats &left = s.windows[LeftWindow];
        QCOMPARE(left.pixels, 4LL);
        QCOMPARE(left.valid, 2LL);
        QCOMPARE(left.above, 1LL);
        QCOMPARE(left.sum, 140.0);
        const WindowSummary summary = summarize(left, static_cast<InvalidPolicy>(policy), 255.0);
        QTEST(summary.mean, "mean");
        QTEST(summary.fraction, "fraction");
    }

    void excludeWithNothingValidIsBlocked()
    {
        DisparityMap map = uniformMap(3, 2, kNaN);
        const FrameStats s = computeWindowStats(map, 120.0, Band{});
        const WindowSummary summary = summarize(s.windows[CenterWindow], InvalidPolicy::Exclude, 255.0);
        QVERIFY(std::isinf(summary.mean) && summary.mean > 0);
        QCOMPARE(summary.fraction, 1.0);
        DecisionParameters p;
        p.invalid = InvalidPolicy::Exclude;
        p.minKnown = 0.0; // the paper's behaviour: blocked everywhere, so rotate
        QVERIFY(evaluate(map, p).decisions.multi == Direction::Rotate);
        p.minKnown = 0.25; // nothing matched at all: stop
        const FrameDecision guarded = evaluate(map, p);
        QVERIFY(guarded.decisions.mean == Direction::Stop && guarded.decisions.threshold == Direction::Stop
                && guarded.decisions.multi == Direction::Stop);
    }

    // The policies only change what an invalid pixel reads as; the guard looks at whether it was
    // matched at all, under every policy, and leaves the section 3 values as they are.
    void guardUnderEveryPolicy_data()
    {
        QTest::addColumn<int>("policy");
        QTest::newRow("zero") << int(InvalidPolicy::Zero);
        QTest::newRow("exclude") << int(InvalidPolicy::Exclude);
        QTest::newRow("obstacle") << int(InvalidPolicy::Obstacle);
    }

    void guardUnderEveryPolicy()
    {
        QFETCH(int, policy);
        // A left window that is 90 % unmatched (a textureless wall), a blocked center, a clear right.
        DisparityMap map = uniformMap(30, 10, 20.0f);
        for (int y = 0; y < 10; ++y) {
            for (int x = 0; x < 10; ++x)
                map.pixels(y, x) = (y == 0) ? 10.0f : kNaN;
            for (int x = 10; x < 20; ++x)
                map.pixels(y, x) = 200.0f;
        }
        DecisionParameters p;
        p.invalid = static_cast<InvalidPolicy>(policy);
        const FrameDecision d = evaluate(map, p);
        QCOMPARE(d.summaries[LeftWindow].known, 0.1);
        QVERIFY(d.summaries[LeftWindow].unknown);
        QVERIFY(!d.summaries[CenterWindow].unknown && !d.summaries[RightWindow].unknown);
        QVERIFY(d.decisions.mean == Direction::Right);
        QVERIFY(d.decisions.threshold == Direction::Right);
        QVERIFY(d.decisions.multi == Direction::Right);
        // The guard does not rewrite section 3: fraction = above / denominator still holds.
        const WindowSummary plain = summarize(d.stats.windows[LeftWindow], p.invalid, p.maxDisparity);
        QCOMPARE(d.summaries[LeftWindow].mean, plain.mean);
        QCOMPARE(d.summaries[LeftWindow].fraction, plain.fraction);
        QCOMPARE(d.summaries[LeftWindow].above, plain.above);
    }

    // A real ground-truth map (Teddy) with its left third covered: the covered window is unknown
    // and never chosen, where the paper's zero policy would read it as free.
    void coveredWindowOnRealGroundTruth()
    {
        auto map = readDisparityMap(STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png", DisparityEncoding{4.0, 0.0});
        QVERIFY2(map, map ? "" : map.error().c_str());
        const int third = map->width() / 3;
        map->pixels.colRange(0, third).setTo(kNaN);
        DecisionParameters p;
        p.threshold = 30.0;
        p.minKnown = 0.0;
        const FrameDecision paper = evaluate(*map, p);
        QVERIFY(paper.decisions.mean == Direction::Left); // mean 0: the paper goes where nothing was seen
        p.minKnown = 0.25;
        const FrameDecision guarded = evaluate(*map, p);
        QVERIFY(guarded.summaries[LeftWindow].unknown);
        QCOMPARE(guarded.summaries[LeftWindow].known, 0.0);
        for (Direction d : {guarded.decisions.mean, guarded.decisions.threshold, guarded.decisions.multi})
            QVERIFY2(d != Direction::Left, toString(d).data());
        QVERIFY(guarded.decisions.mean != Direction::Stop);
    }

    void bands_data()
    {
        QTest::addColumn<double>("top");
        QTest::addColumn<double>("bottom");
        QTest::addColumn<int>("height");
        QTest::addColumn<int>("firstRow");
        QTest::addColumn<int>("endRow");
        QTest::newRow("whole height") << 0.0 << 1.0 << 480 << 0 << 480;
        QTest::newRow("lower half of 375 rows: floor(187.5) = 187") << 0.5 << 1.0 << 375 << 187 << 375;
        QTest::newRow("middle of 10 rows: rows 2..6") << 0.25 << 0.75 << 10 << 2 << 7;
        QTest::newRow("a sliver rounds down to no row") << 0.5 << 0.501 << 375 << 187 << 187;
    }

    void bands()
    {
        QFETCH(double, top);
        QFETCH(double, bottom);
        QFETCH(int, height);
        QFETCH(int, firstRow);
        QFETCH(int, endRow);
        QCOMPARE(rowsOfBand(Band{top, bottom}, height), (RowRange{firstRow, endRow}));

        // Rows inside the band hold 200 (above T), rows outside hold NaN: only the band counts.
        DisparityMap map = uniformMap(6, height, kNaN);
        map.pixels.rowRange(firstRow, endRow).setTo(200.0f);
        const FrameStats s = computeWindowStats(map, 120.0, Band{top, bottom});
        QCOMPARE(s.rows, (RowRange{firstRow, endRow}));
        for (const WindowStats &w : s.windows) {
            QCOMPARE(w.pixels, 2LL * (endRow - firstRow));
            QCOMPARE(w.valid, w.pixels);
            QCOMPARE(w.above, w.pixels);
        }
    }

    void blindBandIsReportedPerWindow()
    {
        DisparityMap map = uniformMap(640, 480, kNaN);
        map.blindColumns = 256; // 0 + 256 disparities: OpenCV searches nothing there
        const FrameStats s = computeWindowStats(map, 120.0, Band{0.5, 1.0});
        QCOMPARE(s.windows[LeftWindow].blind, 240LL * 213);
        QCOMPARE(s.windows[CenterWindow].blind, 240LL * (256 - 213));
        QCOMPARE(s.windows[RightWindow].blind, 0LL);
    }

    // A value in a blind column is not a match (a map from elsewhere may hold anything there):
    // it is invalid, so the window is unknown rather than free.
    void blindColumnsAreNeverValid()
    {
        DisparityMap map = uniformMap(640, 10, 5.0f);
        map.blindColumns = 256;
        const FrameDecision d = evaluate(map, DecisionParameters{});
        QCOMPARE(d.stats.windows[LeftWindow].valid, 0LL);
        QCOMPARE(d.stats.windows[CenterWindow].valid, 10LL * (426 - 256));
        QCOMPARE(d.stats.windows[RightWindow].valid, 10LL * 214);
        QVERIFY(d.summaries[LeftWindow].unknown);
        QVERIFY(d.decisions.mean != Direction::Left && d.decisions.multi != Direction::Left);
    }

    void teddyGroundTruthMatchesPlainComputation_data()
    {
        QTest::addColumn<double>("threshold");
        QTest::addColumn<double>("top");
        QTest::addColumn<double>("bottom");
        QTest::newRow("T = 40, whole map") << 40.0 << 0.0 << 1.0;
        QTest::newRow("T = 30.25, lower half") << 30.25 << 0.5 << 1.0;
        QTest::newRow("T = 12.5 (the smallest disparity), middle band") << 12.5 << 0.2 << 0.8;
    }

    void teddyGroundTruthMatchesPlainComputation()
    {
        QFETCH(double, threshold);
        QFETCH(double, top);
        QFETCH(double, bottom);
        const std::string path = STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png";
        const cv::Mat stored = cv::imread(path, cv::IMREAD_UNCHANGED);
        QCOMPARE(stored.type(), CV_8UC1);
        const auto map = readDisparityMap(path, DisparityEncoding{4.0, 0.0});
        QVERIFY2(map, map ? "" : map.error().c_str());

        const Band band{top, bottom};
        const FrameStats s = computeWindowStats(*map, threshold, band);
        const int y0 = static_cast<int>(std::floor(top * stored.rows));
        const int y1 = static_cast<int>(std::floor(bottom * stored.rows));
        for (int k = 0; k < kWindowCount; ++k) {
            const int x0 = k * stored.cols / 3;
            const int x1 = (k + 1) * stored.cols / 3;
            const PlainWindow plain = plainStats(stored, 4.0, 0.0, threshold, x0, x1, y0, y1);
            const WindowStats &w = s.windows[k];
            QCOMPARE(w.pixels, plain.n);
            QCOMPARE(w.valid, plain.v);
            QCOMPARE(w.above, plain.a);
            QVERIFY(std::abs(w.sum - plain.s) <= 1e-9 * plain.s);
            QVERIFY(plain.v < plain.n); // the map has unknown pixels, so the policies differ

            const double dmax = 255.0;
            const WindowSummary zero = summarize(w, InvalidPolicy::Zero, dmax);
            const WindowSummary exclude = summarize(w, InvalidPolicy::Exclude, dmax);
            const WindowSummary obstacle = summarize(w, InvalidPolicy::Obstacle, dmax);
            const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::abs(b); };
            const double n = double(plain.n), v = double(plain.v), a = double(plain.a);
            QVERIFY(close(zero.mean, plain.s / n));
            QVERIFY(close(zero.fraction, a / n));
            QVERIFY(close(exclude.mean, plain.s / v));
            QVERIFY(close(exclude.fraction, a / v));
            QVERIFY(close(obstacle.mean, (plain.s + (n - v) * dmax) / n));
            QVERIFY(close(obstacle.fraction, (a + n - v) / n));
            // `above` is A of SPEC 3 under each policy, so that fraction = above / denominator.
            QCOMPARE(zero.above, plain.a);
            QCOMPARE(exclude.above, plain.a);
            QCOMPARE(obstacle.above, plain.a + plain.n - plain.v);
        }
    }

    // SPEC 4b: a floor pixel is valid, counts as disparity 0, is never above T, and leaves the
    // known share (4a). 30x10 map, T = 20, the floor seen at 50 px on rows 5..9 (tolerance 2).
    void floorPixelsAreNotObstacles()
    {
        DisparityMap map = uniformMap(30, 10, 10.0f);
        for (int y = 5; y < 10; ++y)
            for (int x = 0; x < 30; ++x)
                map.pixels(y, x) = 50.0f + float((x % 5) - 2); // 48..52: all within the tolerance
        map.pixels(9, 12) = 53.0f;   // beyond the tolerance: an obstacle pixel above T
        map.pixels(7, 15) = kNaN;    // unmatched: not floor, not valid
        map.pixels(2, 11) = 50.0f;   // row 2 sees no floor: an obstacle at 50 px
        FloorProfile floor;
        floor.disparity.assign(10, kNaN);
        for (int y = 5; y < 10; ++y)
            floor.disparity[std::size_t(y)] = 50.0f;
        floor.tolerance = 2.0f;

        const FrameStats off = computeWindowStats(map, 20.0, Band{});
        const FrameStats on = computeWindowStats(map, 20.0, Band{}, floor);
        const WindowStats &c0 = off.windows[CenterWindow];
        const WindowStats &c = on.windows[CenterWindow];
        QCOMPARE(c0.floor, 0);
        QCOMPARE(c0.above, 50); // the 49 matched floor-row pixels and row 2's obstacle
        QCOMPARE(c.pixels, 100);
        QCOMPARE(c.valid, 99);
        QCOMPARE(c.floor, 48);  // 50 floor-row pixels, minus the NaN and the 53 px one
        QCOMPARE(c.above, 2);   // the 53 px pixel and row 2's obstacle
        // Sum: 50 rows-0..4 pixels at 10 (one of them 50), the 53, the floor as 0.
        QCOMPARE(c.sum, 49 * 10.0 + 50.0 + 53.0);
        // q = (V - F) / (N - F) = 51 / 52.
        const WindowSummary s = summarize(c, InvalidPolicy::Zero, 255.0, 0.25);
        QCOMPARE(s.known, 51.0 / 52.0);
        QCOMPARE(s.mean, c.sum / 100.0);
        QCOMPARE(s.fraction, 2.0 / 100.0);
    }

    // A textured floor under a textureless wall: the floor's matches do not make the wall known.
    void texturedFloorDoesNotMakeAWallKnown()
    {
        DisparityMap map = uniformMap(30, 10, kNaN); // rows 0..5: a wall nothing matched
        for (int y = 6; y < 10; ++y)
            for (int x = 0; x < 30; ++x)
                map.pixels(y, x) = 40.0f;
        FloorProfile floor;
        floor.disparity.assign(10, 40.0f);
        const WindowSummary without = summarize(computeWindowStats(map, 20.0, Band{}).windows[CenterWindow],
                                                InvalidPolicy::Zero, 255.0, 0.25);
        const WindowSummary with = summarize(computeWindowStats(map, 20.0, Band{}, floor).windows[CenterWindow],
                                             InvalidPolicy::Zero, 255.0, 0.25);
        QCOMPARE(without.known, 0.4); // the floor makes the window look 40 % known
        QVERIFY(!without.unknown);
        QCOMPARE(with.known, 0.0);    // nothing above the floor was matched
        QVERIFY(with.unknown);

        // A window that is all floor is known (q = 1), and free.
        map.pixels.setTo(40.0f);
        const WindowSummary allFloor = summarize(computeWindowStats(map, 20.0, Band{}, floor).windows[CenterWindow],
                                                 InvalidPolicy::Zero, 255.0, 0.25);
        QCOMPARE(allFloor.known, 1.0);
        QCOMPARE(allFloor.fraction, 0.0);
    }

    // A pitched camera's floor (SPEC 4b's formula) over the whole image: above T without ground
    // handling, so every window is blocked; with it, nothing is.
    void pitchedFloorBlocksOnlyWithoutGround()
    {
        const FloorGeometry geometry{250.0, 0.12, 119.5};
        const CameraMount mount{0.30, 25.0};
        DisparityMap map = uniformMap(320, 240, 0.0f);
        for (int y = 0; y < 240; ++y)
            map.pixels.row(y).setTo(std::max(0.0, floorDisparity(geometry, mount, y)));
        DecisionParameters p;
        p.threshold = 60.0;
        const FrameDecision off = evaluate(map, p);
        QVERIFY(off.decisions.multi == Direction::Rotate);
        QVERIFY(off.summaries[CenterWindow].fraction > 0.25);
        GroundOutcome ground;
        ground.mode = GroundMode::Model;
        ground.mount = mount;
        ground.floor = floorProfile(geometry, mount, 240, 3.0);
        const FrameDecision on = evaluate(map, p, ground);
        QVERIFY(on.decisions == (Decisions{Direction::Forward, Direction::Forward, Direction::Forward}));
        for (const WindowSummary &w : on.summaries)
            QCOMPARE(w.fraction, 0.0);
    }
};

QTEST_APPLESS_MAIN(TestWindowStats)
#include "tst_windowstats.moc"
