// The fill for the decision (SPEC 4d) on synthetic rows, and the known share it leaves alone.
#include "core/decision/DecisionFill.h"
#include "core/decision/WindowStats.h"

#include <QTest>

#include <cmath>
#include <limits>
#include <vector>

using namespace stereoavoid;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

DisparityMap rowMap(const std::vector<float> &row, int blind = 0)
{
    DisparityMap map;
    map.pixels = cv::Mat1f(1, int(row.size()));
    for (std::size_t i = 0; i < row.size(); ++i)
        map.pixels(0, int(i)) = row[i];
    map.blindColumns = blind;
    return map;
}

// Each pixel equal to `expected`, NaN matching NaN.
bool rowIs(const DisparityMap &map, const std::vector<float> &expected)
{
    if (map.width() != int(expected.size()) || map.height() != 1)
        return false;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const float v = map.pixels(0, int(i)), e = expected[i];
        if (std::isnan(e) ? !std::isnan(v) : v != e) {
            qWarning("pixel %d is %g, expected %g", int(i), double(v), double(e));
            return false;
        }
    }
    return true;
}

} // namespace

class TestDecisionFill : public QObject {
    Q_OBJECT

private slots:
    void modeNames()
    {
        for (FillMode mode : {FillMode::Off, FillMode::Near, FillMode::Far})
            QVERIFY(fillModeFromString(toString(mode)) == mode);
        QVERIFY(!fillModeFromString("nearest").has_value());
    }

    void holeBetweenNearAndFarTakesTheNearerByDefault()
    {
        const DisparityMap raw = rowMap({10, 10, kNaN, kNaN, kNaN, 100, 100});
        DisparityMap filled;
        QCOMPARE(fillForDecision(raw, FillParameters{}, filled), 3);
        QVERIFY(rowIs(filled, {10, 10, 100, 100, 100, 100, 100}));
        // The raw map is left as it was: the decisions read the fill, the view and files the raw map.
        QVERIFY(std::isnan(raw.pixels(0, 3)));
    }

    void farTakesTheSmaller()
    {
        DisparityMap filled;
        QCOMPARE(fillForDecision(rowMap({100, kNaN, kNaN, 10}), {FillMode::Far, 64}, filled), 2);
        QVERIFY(rowIs(filled, {100, 10, 10, 10}));
    }

    void offCopies()
    {
        DisparityMap filled;
        QCOMPARE(fillForDecision(rowMap({100, kNaN, 10}, 0), {FillMode::Off, 64}, filled), 0);
        QVERIFY(rowIs(filled, {100, kNaN, 10}));
    }

    void runsLongerThanTheLimitStayInvalid()
    {
        DisparityMap filled;
        const DisparityMap raw = rowMap({50, kNaN, kNaN, kNaN, 60, kNaN, kNaN, 70});
        QCOMPARE(fillForDecision(raw, {FillMode::Near, 2}, filled), 2);
        QVERIFY(rowIs(filled, {50, kNaN, kNaN, kNaN, 60, 70, 70, 70}));
        QCOMPARE(fillForDecision(raw, {FillMode::Near, 3}, filled), 5);
        QVERIFY(rowIs(filled, {50, 60, 60, 60, 60, 70, 70, 70}));
    }

    void runsTouchingTheEdgesAreNotFilled()
    {
        DisparityMap filled;
        QCOMPARE(fillForDecision(rowMap({kNaN, kNaN, 40, kNaN, 40, kNaN}), FillParameters{}, filled), 1);
        QVERIFY(rowIs(filled, {kNaN, kNaN, 40, 40, 40, kNaN}));
    }

    void theBlindBandIsNeverFilledNorANeighbour()
    {
        // Columns 0-2 are blind: whatever they hold, nothing was searched there.
        const DisparityMap raw = rowMap({90, kNaN, 90, kNaN, 30, kNaN, 30}, 3);
        DisparityMap filled;
        QCOMPARE(fillForDecision(raw, FillParameters{}, filled), 1);
        QVERIFY(rowIs(filled, {90, kNaN, 90, kNaN, 30, 30, 30}));
        QCOMPARE(filled.blindColumns, 3);
    }

    void anAllInvalidRowStaysInvalid()
    {
        DisparityMap filled;
        QCOMPARE(fillForDecision(rowMap(std::vector<float>(9, kNaN)), FillParameters{}, filled), 0);
        QVERIFY(rowIs(filled, std::vector<float>(9, kNaN)));
    }

    void eachRowOnItsOwn()
    {
        DisparityMap raw;
        raw.pixels = (cv::Mat1f(3, 4) << 5, kNaN, 7, 7, //
                      kNaN, 8, kNaN, 9,                 //
                      1, kNaN, kNaN, kNaN);
        DisparityMap filled;
        QCOMPARE(fillForDecision(raw, FillParameters{}, filled), 2);
        QCOMPARE(filled.pixels(0, 1), 7.0f);
        QVERIFY(std::isnan(filled.pixels(1, 0)));
        QCOMPARE(filled.pixels(1, 2), 9.0f);
        QVERIFY(std::isnan(filled.pixels(2, 1)) && std::isnan(filled.pixels(2, 3)));
    }

    // The fill changes what the windows count, never how much of them the matcher matched.
    void theKnownShareReadsTheRawMap()
    {
        DisparityMap raw;
        raw.pixels = cv::Mat1f(10, 30, kNaN);
        for (int y = 0; y < 10; ++y) {
            raw.pixels(y, 10) = 150.0f; // center window: columns 10-19, two valid per row
            raw.pixels(y, 19) = 150.0f;
        }
        DisparityMap filled;
        QCOMPARE(fillForDecision(raw, FillParameters{}, filled), 80);
        const FrameStats rawStats = computeWindowStats(raw, 120.0, Band{});
        const FrameStats stats = computeWindowStats(filled, 120.0, Band{}, {}, &raw);
        const WindowStats &c = stats.windows[CenterWindow];
        QCOMPARE(c.valid, 100);
        QCOMPARE(c.above, 100);
        QCOMPARE(c.filled, 80);
        QCOMPARE(knownShare(c), 0.2);
        QCOMPARE(knownShare(c), knownShare(rawStats.windows[CenterWindow]));
        QCOMPARE(summarize(c, InvalidPolicy::Zero, 255.0).fraction, 1.0);
        QCOMPARE(summarize(rawStats.windows[CenterWindow], InvalidPolicy::Zero, 255.0).fraction, 0.2);
        QVERIFY(summarize(c, InvalidPolicy::Zero, 255.0, 0.25).unknown); // still unknown, never filled free
    }

    // Floor pixels among the filled ones leave the known share as the matched floor does not.
    void filledFloorIsNotCountedAsMatchedFloor()
    {
        DisparityMap raw;
        raw.pixels = cv::Mat1f(4, 3, kNaN);
        for (int y = 0; y < 4; ++y) {
            raw.pixels(y, 0) = 20.0f;
            raw.pixels(y, 2) = 20.0f;
        }
        FloorProfile floor;
        floor.disparity.assign(4, 20.0f);
        floor.tolerance = 1.0f;
        DisparityMap filled;
        QCOMPARE(fillForDecision(raw, FillParameters{}, filled), 4);
        const FrameStats rawStats = computeWindowStats(raw, 120.0, Band{}, floor);
        const FrameStats stats = computeWindowStats(filled, 120.0, Band{}, floor, &raw);
        QCOMPARE(stats.windows[CenterWindow].floor, 4);
        QCOMPARE(stats.windows[CenterWindow].filledFloor, 4);
        for (int k = 0; k < kWindowCount; ++k)
            QCOMPARE(knownShare(stats.windows[k]), knownShare(rawStats.windows[k]));
    }
};

QTEST_APPLESS_MAIN(TestDecisionFill)
#include "tst_decisionfill.moc"
