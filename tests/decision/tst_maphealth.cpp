// A map that makes no sense is said to make none, with the likely causes (issue: never silently
// forward on an empty map).
#include "core/decision/MapHealth.h"

#include <QTest>

#include <limits>

using namespace stereoavoid;

namespace {

FrameStats statsOf(float fillShare)
{
    DisparityMap map;
    map.pixels = cv::Mat1f(10, 90, std::numeric_limits<float>::quiet_NaN());
    map.pixels.colRange(0, static_cast<int>(90 * fillShare)).setTo(30.0f);
    return computeWindowStats(map, 120.0, Band{});
}

} // namespace

class TestMapHealth : public QObject
{
    Q_OBJECT

private slots:
    void warnsAfterSeveralPoorFramesInARow()
    {
        MapHealth health;
        QVERIFY(health.update(statsOf(0.1f)).empty());
        QVERIFY(health.update(statsOf(0.1f)).empty());
        const auto warnings = health.update(statsOf(0.1f));
        QCOMPARE(warnings.size(), std::size_t(1));
        const QString text = QString::fromStdString(warnings[0]);
        QVERIFY2(text.startsWith(QLatin1String("only 10 % of the searched view matched, 3 frames in a row")), qPrintable(text));
        QVERIFY(text.contains(QLatin1String("--swap-left-right")) && text.contains(QLatin1String("covered"))
                && text.contains(QLatin1String("calibration")));
        // A good frame ends it; a poor one alone does not bring it back.
        QVERIFY(health.update(statsOf(0.9f)).empty());
        QVERIFY(health.update(statsOf(0.1f)).empty());
    }

    void blindColumnsAreNotCounted()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(10, 90, 30.0f);
        map.blindColumns = 60; // nothing searched there: it does not make the map poor
        const FrameStats stats = computeWindowStats(map, 120.0, Band{});
        QCOMPARE(MapHealth::matchedShare(stats), 1.0);
        MapHealth health;
        for (int i = 0; i < 5; ++i)
            QVERIFY(health.update(stats).empty());
    }

    void resetStartsOver()
    {
        MapHealth health;
        for (int i = 0; i < 3; ++i)
            health.update(statsOf(0.0f));
        health.reset();
        QVERIFY(health.update(statsOf(0.0f)).empty());
    }
};

QTEST_APPLESS_MAIN(TestMapHealth)
#include "tst_maphealth.moc"
