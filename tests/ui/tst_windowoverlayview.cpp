// The view paints the image and the three windows under one transform (checked on grab()).
#include "core/decision/Decision.h"
#include "ui/DirectionStyle.h"
#include "ui/DisparityColorizer.h"
#include "ui/WindowOverlayView.h"

#include <QTest>

using namespace stereoavoid;

namespace {

FrameReport reportFor(const DisparityMap &map)
{
    FrameReport report;
    report.decision = evaluate(map, report.parameters);
    return report;
}

bool isBright(QColor c) { return c.red() > 180 && c.green() > 180 && c.blue() > 180; }

} // namespace

class TestWindowOverlayView : public QObject
{
    Q_OBJECT

private slots:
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

    void blindBandIsHatched()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(120, 300, std::numeric_limits<float>::quiet_NaN());
        map.blindColumns = 150;
        QImage black(300, 120, QImage::Format_RGB32);
        black.fill(Qt::black);
        WindowOverlayView view;
        view.resize(300, 120);
        view.setFrame(black, reportFor(map));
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
