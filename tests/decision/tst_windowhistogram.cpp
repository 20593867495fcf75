// Per-window disparity histograms over the statistics band, checked against a plain loop.
#include "core/disparity/DisparityReader.h"
#include "core/decision/WindowHistogram.h"
#include "core/decision/WindowStats.h"

#include <QTest>

#include <cmath>
#include <limits>

using namespace stereoavoid;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A straightforward computation, kept apart from the optimised one on purpose.
WindowHistogram plainHistogram(const cv::Mat1f &pixels, int x0, int x1, int y0, int y1,
                               double maxDisparity, int bins)
{
    WindowHistogram h;
    h.binWidth = maxDisparity / bins;
    h.counts.assign(static_cast<std::size_t>(bins), 0);
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const float d = pixels(y, x);
            if (std::isnan(d)) {
                ++h.invalid;
                continue;
            }
            double bin = std::floor(d / h.binWidth);
            if (bin < 0)
                bin = 0;
            if (bin > bins - 1)
                bin = bins - 1;
            ++h.counts[static_cast<std::size_t>(bin)];
        }
    }
    return h;
}

// A map with a bit of everything: a ramp, NaN holes, negatives, values past the range and
// infinities (which the statistics count as valid, so the histogram must too).
DisparityMap syntheticMap(int width, int height)
{
    DisparityMap map;
    map.pixels = cv::Mat1f(height, width);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            float d = static_cast<float>((x * 7 + y * 13) % 300) * 0.97f;
            if ((x + 3 * y) % 11 == 0)
                d = kNaN;
            else if ((x * y) % 97 == 5)
                d = -2.0f;
            else if ((x * y) % 89 == 3)
                d = std::numeric_limits<float>::infinity();
            map.pixels(y, x) = d;
        }
    }
    return map;
}

void compareWithPlainLoop(const DisparityMap &map, const Band &band, double maxDisparity, int bins)
{
    const FrameStats stats = computeWindowStats(map, 120.0, band);
    const auto histograms = computeWindowHistograms(map, stats, maxDisparity, bins);
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = stats.windows[k];
        const WindowHistogram expected =
            plainHistogram(map.pixels, w.x, w.x + w.width, stats.rows.top, stats.rows.bottom, maxDisparity, bins);
        const WindowHistogram &h = histograms[k];
        QCOMPARE(h.binWidth, expected.binWidth);
        QCOMPARE(h.counts.size(), expected.counts.size());
        for (std::size_t i = 0; i < h.counts.size(); ++i)
            QVERIFY2(h.counts[i] == expected.counts[i],
                     qPrintable(QStringLiteral("window %1 bin %2: %3, plain loop %4")
                                    .arg(k).arg(i).arg(h.counts[i]).arg(expected.counts[i])));
        QCOMPARE(h.invalid, expected.invalid);

        long long total = h.invalid;
        for (long long c : h.counts)
            total += c;
        QCOMPARE(total, static_cast<long long>(w.pixels)); // every pixel of the window and band once
        QCOMPARE(total - h.invalid, static_cast<long long>(w.valid)); // the same validity as the stats
    }
}

} // namespace

class TestWindowHistogram : public QObject
{
    Q_OBJECT

private slots:
    void syntheticMapMatchesPlainLoop_data()
    {
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<double>("top");
        QTest::addColumn<double>("bottom");
        QTest::addColumn<double>("maxDisparity");
        QTest::addColumn<int>("bins");
        QTest::newRow("whole height, paper range 255 px, 64 bins") << 300 << 120 << 0.0 << 1.0 << 255.0 << 64;
        QTest::newRow("middle band, widths not divisible by 3") << 301 << 97 << 0.25 << 0.75 << 255.0 << 64;
        QTest::newRow("narrow range: most values clamp into the last bin") << 128 << 40 << 0.0 << 1.0 << 40.0 << 10;
        QTest::newRow("one bin") << 64 << 32 << 0.1 << 0.9 << 255.0 << 1;
        QTest::newRow("empty band") << 90 << 30 << 0.5 << 0.5 << 255.0 << 64;
    }

    void syntheticMapMatchesPlainLoop()
    {
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(double, top);
        QFETCH(double, bottom);
        QFETCH(double, maxDisparity);
        QFETCH(int, bins);
        compareWithPlainLoop(syntheticMap(width, height), Band{top, bottom}, maxDisparity, bins);
    }

    void teddyGroundTruthMatchesPlainLoop_data()
    {
        QTest::addColumn<double>("top");
        QTest::addColumn<double>("bottom");
        QTest::addColumn<double>("maxDisparity");
        QTest::addColumn<int>("bins");
        QTest::newRow("whole map, 0..255 px in 64 bins") << 0.0 << 1.0 << 255.0 << 64;
        QTest::newRow("lower half, 0..64 px in 1 px bins") << 0.5 << 1.0 << 64.0 << 64;
        QTest::newRow("top third, 0..40 px: the near part clamps") << 0.0 << 0.34 << 40.0 << 20;
    }

    void teddyGroundTruthMatchesPlainLoop()
    {
        QFETCH(double, top);
        QFETCH(double, bottom);
        QFETCH(double, maxDisparity);
        QFETCH(int, bins);
        const auto map = readDisparityMap(STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png", {4.0, 0.0});
        QVERIFY2(map.has_value(), map ? "" : map.error().c_str());
        QVERIFY(cv::countNonZero(map->validMask()) < map->width() * map->height()); // it has holes
        compareWithPlainLoop(*map, Band{top, bottom}, maxDisparity, bins);
    }

    void spikeLandsInItsBin()
    {
        // 10 px everywhere, one window of NaN: bin floor(10 / 4) = 2 holds every valid pixel.
        DisparityMap map;
        map.pixels = cv::Mat1f(30, 90, 10.0f);
        map.pixels(cv::Rect(60, 0, 30, 30)) = kNaN;
        const FrameStats stats = computeWindowStats(map, 120.0, Band{});
        const auto h = computeWindowHistograms(map, stats, 256.0, 64);
        QCOMPARE(h[LeftWindow].binWidth, 4.0);
        QCOMPARE(h[LeftWindow].counts[2], 900LL);
        QCOMPARE(h[CenterWindow].counts[2], 900LL);
        QCOMPARE(h[RightWindow].counts[2], 0LL);
        QCOMPARE(h[RightWindow].invalid, 900LL);
        QCOMPARE(h[LeftWindow].invalid, 0LL);
    }

    void edgesAndClamping()
    {
        // Bin i holds [i w, (i + 1) w): a value on an edge starts the next bin; the top of the
        // range and anything beyond go into the last bin, negatives into the first.
        DisparityMap map;
        map.pixels = cv::Mat1f(1, 3, 0.0f);
        const FrameStats stats = computeWindowStats(map, 120.0, Band{});
        const float values[] = {-5.0f, 0.0f, 4.0f, 7.99f, 255.0f, 256.0f, 1000.0f,
                                std::numeric_limits<float>::infinity()};
        const int expectedBin[] = {0, 0, 1, 1, 63, 63, 63, 63};
        for (std::size_t i = 0; i < std::size(values); ++i) {
            map.pixels(0, 0) = values[i];
            const auto h = computeWindowHistograms(map, stats, 256.0, 64);
            QVERIFY2(h[LeftWindow].counts[static_cast<std::size_t>(expectedBin[i])] == 1,
                     qPrintable(QStringLiteral("value %1").arg(values[i])));
        }
    }

    void degenerateRangeKeepsCounts()
    {
        // No usable range: nothing to divide by, every valid pixel still counted once.
        DisparityMap map;
        map.pixels = cv::Mat1f(4, 6, 50.0f);
        map.pixels(0, 0) = kNaN;
        const FrameStats stats = computeWindowStats(map, 120.0, Band{});
        const auto h = computeWindowHistograms(map, stats, 0.0, 0);
        QCOMPARE(h[LeftWindow].counts.size(), std::size_t(1));
        QCOMPARE(h[LeftWindow].counts[0], 7LL);
        QCOMPARE(h[LeftWindow].invalid, 1LL);
    }
};

QTEST_MAIN(TestWindowHistogram)
#include "tst_windowhistogram.moc"
