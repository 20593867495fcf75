// The reference and the disparity view at one scale: equal cells whatever the room, the colour bar
// outside both, the same image pixel at corresponding places, the arrangement that shows the
// images larger unless the operator chose one.
#include "ui/ColorBar.h"
#include "ui/ViewPair.h"
#include "ui/WindowOverlayView.h"

#include <QSignalSpy>
#include <QTest>

using namespace stereoavoid;

namespace {

FrameReport reportFor(QSize size)
{
    FrameReport r;
    r.decision.stats.width = size.width();
    r.decision.stats.height = size.height();
    r.decision.stats.rows = RowRange{0, size.height()};
    r.decision.stats.windows = windowColumns(size.width());
    return r;
}

} // namespace

class TestViewPair : public QObject
{
    Q_OBJECT

private slots:
    void bothViewsGetTheSameCell_data()
    {
        QTest::addColumn<QSize>("room");
        QTest::addColumn<QSize>("image");
        QTest::addColumn<int>("arrangement"); // -1: left to choose, 0: side by side, 1: stacked
        QTest::newRow("odd width, side by side") << QSize(1001, 500) << QSize(640, 480) << 0;
        QTest::newRow("odd height, stacked") << QSize(700, 901) << QSize(640, 480) << 1;
        QTest::newRow("wide room, left to choose") << QSize(1700, 420) << QSize(640, 480) << -1;
        QTest::newRow("tall room, left to choose") << QSize(560, 760) << QSize(640, 480) << -1;
        QTest::newRow("a 320x240 image, side by side") << QSize(1203, 611) << QSize(320, 240) << 0;
        QTest::newRow("a 1280x480 image, stacked") << QSize(777, 777) << QSize(1280, 480) << 1;
    }

    void bothViewsGetTheSameCell()
    {
        QFETCH(QSize, room);
        QFETCH(QSize, image);
        QFETCH(int, arrangement);
        ViewPair pair;
        if (arrangement >= 0)
            pair.setArrangement(arrangement == 1);
        pair.resize(room);
        pair.setImageSize(image);
        QImage grey(image, QImage::Format_Grayscale8);
        grey.fill(90);
        pair.referenceView()->setFrame(grey, reportFor(image));
        pair.disparityView()->setFrame(grey, reportFor(image));
        pair.show();
        QVERIFY(QTest::qWaitForWindowExposed(&pair));

        WindowOverlayView *reference = pair.referenceView();
        WindowOverlayView *disparity = pair.disparityView();
        QCOMPARE(reference->size(), disparity->size());
        QCOMPARE(reference->imageToWidget(), disparity->imageToWidget());
        const bool stacked = pair.isStacked();
        if (arrangement >= 0)
            QCOMPARE(stacked, arrangement == 1);
        else
            QCOMPARE(stacked, room.width() < room.height() * 2); // these two rooms leave no doubt
        // A pixel of one beside (or above) the same pixel of the other.
        const QTransform t = reference->imageToWidget();
        for (const QPointF pixel : {QPointF(0, 0), QPointF(image.width() / 2.0, image.height() / 3.0),
                                    QPointF(image.width(), image.height())}) {
            const QPointF a = reference->mapToParent(t.map(pixel));
            const QPointF b = disparity->mapToParent(t.map(pixel));
            QCOMPARE(stacked ? a.x() : a.y(), stacked ? b.x() : b.y());
        }
        // The colour bar beside the disparity view, inside the room, over neither image.
        const QRect bar = pair.colorBar()->geometry();
        QVERIFY(!bar.intersects(reference->geometry()));
        QVERIFY(!bar.intersects(disparity->geometry()));
        QVERIFY(QRect(QPoint(0, 0), room).contains(bar));
        QVERIFY(bar.left() > disparity->geometry().right());
        QVERIFY(bar.top() >= disparity->geometry().top() && bar.bottom() <= disparity->geometry().bottom());
        QVERIFY(QRect(QPoint(0, 0), room).contains(disparity->geometry()));
    }

    void leftToChooseItTakesTheLargerImages()
    {
        ViewPair pair;
        pair.show(); // a hidden widget is laid out when shown
        QVERIFY(QTest::qWaitForWindowExposed(&pair));
        QSignalSpy changed(&pair, &ViewPair::stackedChanged);
        pair.resize(1800, 450);
        QVERIFY(!pair.isStacked());
        QVERIFY(pair.scaleFor(false) > pair.scaleFor(true));
        QCOMPARE(changed.count(), 1);
        pair.resize(600, 900);
        QVERIFY(pair.isStacked());
        QVERIFY(pair.scaleFor(true) > pair.scaleFor(false));
        QCOMPARE(changed.count(), 2);

        // The operator's choice holds whatever the room.
        pair.setArrangement(false);
        QVERIFY(!pair.isStacked());
        pair.resize(600, 1000);
        QVERIFY(!pair.isStacked());
        QCOMPARE(pair.arrangement(), std::optional<bool>(false));
        // Side by side needs a wider minimum than stacked.
        const int sideBySide = pair.minimumSizeHint().width();
        pair.setArrangement(std::nullopt);
        QVERIFY(pair.isStacked());
        QVERIFY(pair.minimumSizeHint().width() < sideBySide);
    }
};

QTEST_MAIN(TestViewPair)
#include "tst_viewpair.moc"
