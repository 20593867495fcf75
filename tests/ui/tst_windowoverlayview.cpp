// The view paints the image and the three windows under one transform (checked on grab()).
#include "core/decision/Decision.h"
#include "ui/DecisionMasks.h"
#include "ui/DirectionStyle.h"
#include "ui/DisparityColorizer.h"
#include "ui/WindowOverlayView.h"

#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>

#include <cmath>

using namespace stereoavoid;

namespace {

FrameReport reportFor(const DisparityMap &map, double minKnown = DecisionParameters{}.minKnown)
{
    FrameReport report;
    report.parameters.minKnown = minKnown;
    report.decision = evaluate(map, report.parameters);
    return report;
}

bool isBright(QColor c) { return c.red() > 180 && c.green() > 180 && c.blue() > 180; }

bool near(QColor a, QColor b, int tolerance = 30)
{
    return qAbs(a.red() - b.red()) <= tolerance && qAbs(a.green() - b.green()) <= tolerance
        && qAbs(a.blue() - b.blue()) <= tolerance;
}

// 120 x 300: the left window unmatched (unknown), the center near (blocked), the right far
// (free): multi goes right.
DisparityMap unknownBlockedFree()
{
    DisparityMap map;
    map.pixels = cv::Mat1f(120, 300, 10.0f);
    map.pixels.colRange(0, 100).setTo(std::numeric_limits<float>::quiet_NaN());
    map.pixels.colRange(100, 200).setTo(200.0f);
    return map;
}

QImage filled(QColor colour)
{
    QImage image(300, 120, QImage::Format_RGB32);
    image.fill(colour);
    return image;
}

// Pixels of the image rectangle (in image pixels) that keep the colour of the image under them.
int untouched(const QImage &shot, const QTransform &t, const QRect &area, QColor background)
{
    int count = 0;
    const QRect widget = t.mapRect(area);
    for (int y = widget.top(); y <= widget.bottom(); ++y) {
        for (int x = widget.left(); x <= widget.right(); ++x)
            count += shot.pixelColor(x, y) == background;
    }
    return count;
}

} // namespace

class TestWindowOverlayView : public QObject
{
    Q_OBJECT

private slots:
    // Floor pixels get their own tint and never the above-T one (SPEC 4b: floor is never above T).
    void floorIsTintedApartFromAboveT()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(4, 6, 10.0f);
        map.pixels.row(3).setTo(80.0f); // the floor on row 3, above T = 50
        map.pixels(3, 5) = 95.0f;       // beyond the tolerance: an obstacle
        map.pixels(1, 1) = 70.0f;       // no floor on row 1: an obstacle
        map.blindColumns = 1;
        FloorProfile floor;
        floor.disparity = {std::nanf(""), std::nanf(""), std::nanf(""), 80.0f};
        floor.tolerance = 3.0f;
        const DecisionMasks masks = decisionMasks(map, 50.0, floor);
        const QImage &above = masks.above;
        const QImage &floorMask = masks.floor;
        QCOMPARE(above.format(), QImage::Format_Alpha8);
        QCOMPARE(qAlpha(above.pixel(1, 1)), 255);
        QCOMPARE(qAlpha(above.pixel(5, 3)), 255);
        QCOMPARE(qAlpha(above.pixel(2, 3)), 0);
        QCOMPARE(qAlpha(floorMask.pixel(2, 3)), 255);
        QCOMPARE(qAlpha(floorMask.pixel(5, 3)), 0);
        QCOMPARE(qAlpha(floorMask.pixel(0, 3)), 0); // the blind band is never floor
        QCOMPARE(qAlpha(floorMask.pixel(1, 1)), 0);
        // Without ground handling: no floor mask, and the whole row is above T.
        const DecisionMasks off = decisionMasks(map, 50.0, FloorProfile{});
        QVERIFY(off.floor.isNull());
        QCOMPARE(qAlpha(off.above.pixel(2, 3)), 255);
    }

    void overlaysAreWhereTheWindowsAre()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(120, 300, 10.0f); // far everywhere: multi says forward
        QImage black(300, 120, QImage::Format_RGB32);
        black.fill(Qt::black);

        WindowOverlayView view;
        view.resize(600, 240); // exactly twice the image: image pixel x -> widget 2x
        view.setFrame(black, reportFor(map));
        const QImage shot = view.grab().toImage();

        const QTransform t = view.imageToWidget();
        QCOMPARE(t.map(QPointF(100, 60)), QPointF(200, 120));

        // The boundary between left and center (image column 100) is drawn in the center's
        // highlight colour (the suggestion is forward); mid-window is the black image.
        const QColor forward = directionColor(Direction::Forward);
        const QColor atBoundary = shot.pixelColor(201, 180);
        QVERIFY2(qAbs(atBoundary.green() - forward.green()) < 40 && atBoundary.red() < 120,
                 qPrintable(atBoundary.name()));
        QCOMPARE(shot.pixelColor(100, 200), QColor(Qt::black)); // inside the left window, below its label
        QVERIFY2(isBright(shot.pixelColor(1, 180)), qPrintable(shot.pixelColor(1, 180).name())); // left edge
        QCOMPARE(shot.pixelColor(500, 200), QColor(Qt::black));
    }

    // At --downscale the reference is the full-size image and the report the processed map's:
    // the windows and the cursor are in map pixels, the image is scaled onto the map.
    void aFullSizeImageUnderAProcessedMap()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(120, 300, 10.0f);
        QImage image(600, 240, QImage::Format_RGB32);
        image.fill(Qt::black);
        image.setPixelColor(450, 100, Qt::red); // full-size pixel (450, 100) is map pixel (225, 50)

        WindowOverlayView view;
        view.resize(600, 240);
        view.setFrame(image, reportFor(map));
        const QTransform t = view.imageToWidget();
        QCOMPARE(t.map(QPointF(100, 60)), QPointF(200, 120)); // map pixels, twice in the widget
        const QImage shot = view.grab().toImage();
        QVERIFY2(shot.pixelColor(450, 100).red() > 100, qPrintable(shot.pixelColor(450, 100).name()));
        const QColor forward = directionColor(Direction::Forward);
        const QColor atBoundary = shot.pixelColor(201, 180); // map column 100: left | center
        QVERIFY2(qAbs(atBoundary.green() - forward.green()) < 40 && atBoundary.red() < 120,
                 qPrintable(atBoundary.name()));

        QSignalSpy moved(&view, &WindowOverlayView::cursorMoved);
        QMouseEvent move(QEvent::MouseMove, QPointF(451, 101), view.mapToGlobal(QPointF(451, 101)), Qt::NoButton,
                         Qt::NoButton, Qt::NoModifier);
        QCoreApplication::sendEvent(&view, &move);
        QCOMPARE(moved.size(), 1);
        QCOMPARE(moved.at(0).at(0).toPoint(), QPoint(225, 50));
    }

    void blindBandIsHatched()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(120, 300, std::numeric_limits<float>::quiet_NaN());
        map.blindColumns = 150;
        QImage black(300, 120, QImage::Format_RGB32);
        black.fill(Qt::black);
        WindowOverlayView view;
        view.resize(300, 120);
        view.setFrame(black, reportFor(map, 0.0)); // min-known 0: no window unknown, only the band hatched
        const QImage shot = view.grab().toImage();
        const QTransform t = view.imageToWidget();
        const auto lit = [&](int x, int y) { return shot.pixelColor(t.map(QPoint(x, y))).lightness() > 40; };
        int hatchedInBand = 0, hatchedOutside = 0;
        for (int y = 60; y < 110; ++y) {
            for (int x = 10; x < 140; ++x)
                hatchedInBand += lit(x, y);
            for (int x = 160; x < 190; ++x) // center window, right of the band
                hatchedOutside += lit(x, y);
            for (int x = 210; x < 290; ++x) // right window
                hatchedOutside += lit(x, y);
        }
        QVERIFY2(hatchedInBand > 300, qPrintable(QString::number(hatchedInBand)));
        QVERIFY2(hatchedOutside == 0, qPrintable(QString::number(hatchedOutside)));
    }

    void unknownLooksUnlikeBlocked_data()
    {
        QTest::addColumn<QColor>("background");
        QTest::newRow("black reference") << QColor(Qt::black);
        QTest::newRow("white reference") << QColor(Qt::white);
        QTest::newRow("mid-grey reference") << QColor(128, 128, 128);
        QTest::newRow("disparity view, far blue") << QColor(20, 40, 200);
    }

    void unknownLooksUnlikeBlocked()
    {
        QFETCH(QColor, background);
        const FrameReport report = reportFor(unknownBlockedFree());
        QVERIFY(report.decision.summaries[LeftWindow].unknown);
        QVERIFY(!report.decision.summaries[CenterWindow].unknown);
        QVERIFY(report.decision.summaries[CenterWindow].fraction >= report.parameters.rate); // blocked
        QVERIFY(report.decision.suggestion == Direction::Right);

        WindowOverlayView view;
        view.resize(600, 240);
        view.setFrame(filled(background), report);
        const QImage shot = view.grab().toImage();
        const QTransform t = view.imageToWidget();

        // Below the labels: the blocked window shows its image untouched, the unknown one nowhere.
        const QRect unknownInside(5, 40, 90, 75), blockedInside(105, 40, 90, 75);
        const int blockedArea = t.mapRect(blockedInside).width() * t.mapRect(blockedInside).height();
        QCOMPARE(untouched(shot, t, blockedInside, background), blockedArea);
        QCOMPARE(untouched(shot, t, unknownInside, background), 0);

        // Outlines along the top edge: the blocked one solid white, the unknown one dashed, light
        // grey on dark, on any image.
        int light = 0, dark = 0;
        for (int x = 20; x < 180; ++x) {
            const QColor c = shot.pixelColor(x, 1);
            QVERIFY2(!isBright(c), qPrintable(c.name()));
            light += near(c, QColor(170, 170, 170), 12);
            dark += near(c, QColor(50, 50, 50), 12);
        }
        QVERIFY2(light > 40 && dark > 20, qPrintable(QStringLiteral("%1 light, %2 dark").arg(light).arg(dark)));
        for (int x = 220; x < 380; ++x)
            QVERIFY2(isBright(shot.pixelColor(x, 1)), qPrintable(QString::number(x)));
        // The chosen right window in the right's colour.
        QVERIFY2(near(shot.pixelColor(401, 180), directionColor(Direction::Right)), qPrintable(shot.pixelColor(401, 180).name()));

        QCOMPARE(view.windowLabel(LeftWindow).value(0), QStringLiteral("left  unknown (q 0 %)"));
        QCOMPARE(view.windowLabel(CenterWindow).value(0), QStringLiteral("center  200.0 px"));
        QCOMPARE(view.windowLabel(CenterWindow).value(1), QStringLiteral("> T 100.0 %"));
    }

    void anUnknownWindowIsNeverChosen()
    {
        // A report that names an unknown window as the suggestion (it cannot come from the
        // decision): the outline stays the unknown one.
        FrameReport report = reportFor(unknownBlockedFree());
        report.decision.suggestion = Direction::Left;
        report.decision.summaries[LeftWindow].known = 0.12;
        WindowOverlayView view;
        view.resize(600, 240);
        view.setFrame(filled(Qt::black), report);
        QImage shot = view.grab().toImage();
        const QColor left = directionColor(Direction::Left);
        for (int y = 0; y < shot.height(); ++y) {
            for (int x = 0; x < 200; ++x)
                QVERIFY2(!near(shot.pixelColor(x, y), left), qPrintable(QStringLiteral("(%1, %2)").arg(x).arg(y)));
        }
        QCOMPARE(view.windowLabel(LeftWindow).value(0), QStringLiteral("left  unknown (q 12 %)"));

        // Nothing matched anywhere: stop, and no window is highlighted in any direction's colour.
        DisparityMap blind;
        blind.pixels = cv::Mat1f(120, 300, std::numeric_limits<float>::quiet_NaN());
        report = reportFor(blind);
        QVERIFY(report.decision.suggestion == Direction::Stop);
        view.setFrame(filled(Qt::black), report);
        shot = view.grab().toImage();
        for (int y = 0; y < shot.height(); y += 2) {
            for (int x = 0; x < shot.width(); x += 2) {
                for (Direction d : {Direction::Forward, Direction::Left, Direction::Rotate, Direction::Stop})
                    QVERIFY2(!near(shot.pixelColor(x, y), directionColor(d)),
                             qPrintable(QStringLiteral("(%1, %2) is %3").arg(x).arg(y).arg(shot.pixelColor(x, y).name())));
            }
        }
        for (int k = 0; k < kWindowCount; ++k)
            QVERIFY2(view.windowLabel(k).value(0).endsWith(QLatin1String("unknown (q 0 %)")), qPrintable(view.windowLabel(k).value(0)));
    }

    void colourScaleIsFixedToTheSearchRange()
    {
        const DisparityColorizer colorizer(0, 255);
        DisparityMap a, b;
        a.pixels = cv::Mat1f(1, 3, 100.0f);
        b.pixels = cv::Mat1f(1, 3, 100.0f);
        b.pixels(0, 0) = 10.0f;  // a different min-max must not change the colour of 100
        b.pixels(0, 2) = std::numeric_limits<float>::quiet_NaN();
        const QImage ia = colorizer.colorize(a);
        const QImage ib = colorizer.colorize(b);
        QCOMPARE(ia.pixelColor(1, 0), ib.pixelColor(1, 0));
        QCOMPARE(ib.pixelColor(1, 0), colorizer.colorOf(100.0));
        QCOMPARE(ib.pixelColor(2, 0), DisparityColorizer::invalidColor());
        QVERIFY(colorizer.colorOf(0) != colorizer.colorOf(255));
    }
};

QTEST_MAIN(TestWindowOverlayView)
#include "tst_windowoverlayview.moc"
