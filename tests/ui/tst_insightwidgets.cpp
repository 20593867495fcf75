// The small painted widgets around the disparity view, checked on grab() pixels: the fraction
// bar, the colour bar, the per-window histograms, the suggestion timeline, the statistics table
// and the sweep plot.
#include "core/decision/Decision.h"
#include "core/decision/WindowHistogram.h"
#include "ui/ColorBar.h"
#include "ui/DirectionStyle.h"
#include "ui/DisparityColorizer.h"
#include "ui/DisparityHistogram.h"
#include "ui/FractionBar.h"
#include "ui/SuggestionTimeline.h"
#include "ui/SweepPlot.h"
#include "ui/WindowStatsPanel.h"
#include "ui/WindowStyle.h"

#include <QLabel>
#include <QTest>

#include <cmath>

using namespace stereoavoid;
using namespace std::chrono_literals;

Q_DECLARE_METATYPE(Direction)

namespace {

bool near(QColor a, QColor b, int tolerance)
{
    return qAbs(a.red() - b.red()) <= tolerance && qAbs(a.green() - b.green()) <= tolerance
        && qAbs(a.blue() - b.blue()) <= tolerance;
}

QString describe(QColor actual, QColor expected)
{
    return QStringLiteral("got %1, expected %2").arg(actual.name(), expected.name());
}

int px(double v) { return static_cast<int>(std::floor(v)); }

Decisions multiOnly(Direction multi)
{
    Decisions d;
    d.mean = Direction::Forward;
    d.threshold = Direction::Forward;
    d.multi = multi;
    return d;
}

// Every pixel of the rectangle, rounded inward.
bool anyPixel(const QImage &image, const QRectF &area, const QColor &colour)
{
    for (int y = px(area.top()) + 1; y < px(area.bottom()); ++y) {
        for (int x = px(area.left()) + 1; x < px(area.right()); ++x) {
            if (image.pixelColor(x, y) == colour)
                return true;
        }
    }
    return false;
}

} // namespace

class TestInsightWidgets : public QObject
{
    Q_OBJECT

private slots:
    // ---- FractionBar -------------------------------------------------------------------------

    void fractionBarColourTellsTheOutcome_data()
    {
        QTest::addColumn<double>("fraction");
        QTest::addColumn<double>("rate");
        QTest::addColumn<bool>("blocked");
        QTest::newRow("figure 4 center: 16.2 % below r 20 %, goes") << 10037.0 / 61880.0 << 0.20 << false;
        QTest::newRow("exactly r: blocked (fraction < r goes)") << 0.20 << 0.20 << true;
        QTest::newRow("figure 5 center: 88 % above r, blocked") << 54493.0 / 61880.0 << 0.20 << true;
        QTest::newRow("30 % with r 50 %: goes") << 0.30 << 0.50 << false;
    }

    void fractionBarColourTellsTheOutcome()
    {
        QFETCH(double, fraction);
        QFETCH(double, rate);
        QFETCH(bool, blocked);
        FractionBar bar;
        bar.resize(200, 40); // taller than usual, so that rows near the top are clear of the text
        bar.setValues(fraction, rate);
        QCOMPARE(bar.fraction(), fraction);
        QCOMPARE(bar.rate(), rate);
        QCOMPARE(bar.blocked(), blocked);
        const QImage shot = bar.grab().toImage();
        const QRectF area = bar.barRect();

        const QColor expected = blocked ? FractionBar::blockedColor() : FractionBar::goColor();
        const QColor fill = shot.pixelColor(px(area.left() + 3), 4);
        QVERIFY2(fill == expected, qPrintable(describe(fill, expected)));
        const QColor empty = shot.pixelColor(px(area.right() - 3), 4); // beyond the fraction
        QVERIFY2(empty == bar.palette().color(QPalette::Base), qPrintable(empty.name()));
        QVERIFY(FractionBar::goColor() != FractionBar::blockedColor());
    }

    void fractionBarMarksTheRate_data()
    {
        QTest::addColumn<double>("fraction");
        QTest::addColumn<double>("rate");
        QTest::newRow("default r 20 %, empty bar") << 0.0 << 0.20;
        QTest::newRow("r 50 % over a blocked fill") << 0.80 << 0.50;
        QTest::newRow("r 75 %, fill short of it") << 0.40 << 0.75;
    }

    void fractionBarMarksTheRate()
    {
        QFETCH(double, fraction);
        QFETCH(double, rate);
        FractionBar bar;
        bar.resize(200, 40);
        bar.setValues(fraction, rate);
        const QImage shot = bar.grab().toImage();
        const QColor mark = bar.palette().color(QPalette::WindowText);
        const QRectF area = bar.barRect();
        const double expectedX = area.left() + rate * area.width();
        int first = -1, last = -1;
        for (int x = 0; x < shot.width(); ++x) {
            if (shot.pixelColor(x, 4) == mark) {
                if (first < 0)
                    first = x;
                last = x;
            }
        }
        QVERIFY2(first >= 0, "no r mark in the row");
        QVERIFY2(std::abs(first - expectedX) <= 1.5 && std::abs(last - expectedX) <= 1.5,
                 qPrintable(QStringLiteral("mark in columns %1..%2, r at %3").arg(first).arg(last).arg(expectedX)));
    }

    void fractionBarSizeHint()
    {
        FractionBar bar;
        QVERIFY(bar.sizeHint().width() >= 120);
        QVERIFY(bar.sizeHint().height() >= 18);
        QVERIFY(bar.minimumSizeHint().height() > QFontMetrics(bar.font()).height());
    }

    // ---- ColorBar ----------------------------------------------------------------------------

    void colorBarFollowsTheColorizer_data()
    {
        QTest::addColumn<double>("minDisparity");
        QTest::addColumn<double>("maxDisparity");
        QTest::addColumn<double>("disparity");
        QTest::newRow("paper range, far (10 px)") << 0.0 << 255.0 << 10.0;
        QTest::newRow("paper range, 64 px") << 0.0 << 255.0 << 64.0;
        QTest::newRow("paper range, near (230 px)") << 0.0 << 255.0 << 230.0;
        QTest::newRow("min disparity 16, 48 px") << 16.0 << 80.0 << 48.0;
        QTest::newRow("min disparity 16, 75 px") << 16.0 << 80.0 << 75.0;
    }

    void colorBarFollowsTheColorizer()
    {
        QFETCH(double, minDisparity);
        QFETCH(double, maxDisparity);
        QFETCH(double, disparity);
        ColorBar bar;
        bar.resize(200, 400);
        bar.setRange(minDisparity, maxDisparity);
        bar.setThreshold(maxDisparity + 1.0); // no T line in the way
        const QImage shot = bar.grab().toImage();
        const DisparityColorizer colorizer(minDisparity, maxDisparity);
        const QRectF area = bar.barRect();

        // The mapping is linear over the bar, largest at the top.
        QVERIFY(std::abs(bar.yOfDisparity(maxDisparity) - area.top()) < 1e-9);
        QVERIFY(std::abs(bar.yOfDisparity(minDisparity) - area.bottom()) < 1e-9);

        const int x = px(area.center().x());
        const QColor atD = shot.pixelColor(x, px(bar.yOfDisparity(disparity)));
        QVERIFY2(near(atD, colorizer.colorOf(disparity), 12), qPrintable(describe(atD, colorizer.colorOf(disparity))));
        const QColor top = shot.pixelColor(x, px(area.top()) + 1);
        QVERIFY2(near(top, colorizer.colorOf(maxDisparity), 12), qPrintable(describe(top, colorizer.colorOf(maxDisparity))));
        const QColor bottom = shot.pixelColor(x, px(area.bottom()) - 1);
        QVERIFY2(near(bottom, colorizer.colorOf(minDisparity), 12),
                 qPrintable(describe(bottom, colorizer.colorOf(minDisparity))));
    }

    void colorBarHasAnInvalidSwatch()
    {
        ColorBar bar;
        bar.resize(200, 300);
        const QImage shot = bar.grab().toImage();
        const QRectF swatch = bar.invalidSwatchRect();
        QVERIFY(swatch.top() > bar.barRect().bottom()); // apart from the scale
        QCOMPARE(shot.pixelColor(swatch.center().toPoint()), DisparityColorizer::invalidColor());
        QVERIFY(!anyPixel(shot, bar.barRect(), DisparityColorizer::invalidColor()));
    }

    void colorBarMarksT_data()
    {
        QTest::addColumn<double>("threshold");
        QTest::newRow("paper T 120 px") << 120.0;
        QTest::newRow("T 40 px") << 40.0;
        QTest::newRow("T 200 px") << 200.0;
    }

    void colorBarMarksT()
    {
        QFETCH(double, threshold);
        ColorBar bar;
        bar.resize(200, 400);
        bar.setRange(0, 255);
        bar.setThreshold(threshold);
        QCOMPARE(bar.threshold(), threshold);
        const QImage shot = bar.grab().toImage();
        const int x = px(bar.barRect().center().x());
        const double y = bar.yOfDisparity(threshold);

        int whiteRow = -1;
        for (int row = px(y) - 2; row <= px(y) + 2; ++row) {
            if (shot.pixelColor(x, row) == QColor(255, 255, 255))
                whiteRow = row;
        }
        QVERIFY2(whiteRow >= 0, qPrintable(QStringLiteral("no T line near row %1").arg(y)));
        // Away from the line the scale shows again.
        const DisparityColorizer colorizer(0, 255);
        const QColor below = shot.pixelColor(x, px(y) + 6);
        const double dBelow = 255.0 * (bar.barRect().bottom() - (px(y) + 6.5)) / bar.barRect().height();
        QVERIFY2(near(below, colorizer.colorOf(dBelow), 12), qPrintable(describe(below, colorizer.colorOf(dBelow))));
    }

    void colorBarDepthLabels()
    {
        ColorBar bar;
        QCOMPARE(bar.tickLabel(64), QStringLiteral("64 px"));
        const int narrow = bar.sizeHint().width();
        bar.setDepthScale(512.0 * 0.12); // Bumblebee2 at 640x480: f B = 61.44 px m
        QCOMPARE(bar.tickLabel(0), QStringLiteral("0 px  inf"));
        QCOMPARE(bar.tickLabel(120), QStringLiteral("120 px  0.51 m")); // about the paper's 50 cm
        QCOMPARE(bar.tickLabel(4), QStringLiteral("4 px  15.4 m"));
        QVERIFY(bar.sizeHint().width() > narrow);
        bar.setDepthScale(-1.0); // not a calibration
        QVERIFY(!bar.depthScale().has_value());
        QCOMPARE(bar.tickLabel(120), QStringLiteral("120 px"));
    }

    // ---- DisparityHistogram ------------------------------------------------------------------

    void histogramDrawsTAndSpikes_data()
    {
        QTest::addColumn<int>("window");
        QTest::addColumn<int>("spikeBin");
        QTest::addColumn<bool>("aboveT");
        QTest::newRow("center window, near obstacle at 160 px (above T)") << int(CenterWindow) << 40 << true;
        QTest::newRow("left window, far floor at 40 px (below T)") << int(LeftWindow) << 10 << false;
        QTest::newRow("right window, last bin (clamped values)") << int(RightWindow) << 63 << true;
    }

    // T beyond the plotted range (a map given with another range) still shows at the edge.
    void histogramShowsTOutsideItsRange()
    {
        std::array<WindowHistogram, kWindowCount> histograms;
        for (WindowHistogram &h : histograms) {
            h.binWidth = 63.0 / 64;
            h.counts.assign(64, 0);
        }
        DisparityHistogram view;
        view.resize(300, 200);
        view.setHistograms(histograms, 63.0, 120.0);
        const QImage shot = view.grab().toImage();
        for (int k = 0; k < kWindowCount; ++k) {
            const QRectF plot = view.plotRect(k);
            bool edge = false;
            for (int y = px(plot.top()) + 2; y < px(plot.bottom()) - 2 && !edge; ++y)
                edge = shot.pixelColor(px(plot.right()) - 1, y) == view.thresholdColor();
            QVERIFY2(edge, qPrintable(QStringLiteral("no T at the right edge of plot %1").arg(k)));
        }
    }

    void histogramDrawsTAndSpikes()
    {
        QFETCH(int, window);
        QFETCH(int, spikeBin);
        QFETCH(bool, aboveT);
        const double maxDisparity = 255.0;
        const double threshold = 120.0;
        std::array<WindowHistogram, kWindowCount> histograms;
        for (WindowHistogram &h : histograms) {
            h.binWidth = maxDisparity / 64;
            h.counts.assign(64, 10);
            h.invalid = 100;
        }
        histograms[window].counts[spikeBin] = 1000;

        DisparityHistogram view;
        view.resize(300, 200);
        view.setHistograms(histograms, maxDisparity, threshold);
        const QImage shot = view.grab().toImage();
        const QColor background = view.palette().color(QPalette::Base);

        for (int k = 0; k < kWindowCount; ++k) {
            const QRectF plot = view.plotRect(k);
            const int midY = px(plot.center().y());
            // T at its place on the shared x axis, in every plot.
            const double tx = plot.left() + threshold / maxDisparity * plot.width();
            QVERIFY(std::abs(view.xOfDisparity(threshold) - tx) < 1e-9);
            bool line = false;
            for (int x = px(tx) - 1; x <= px(tx) + 1; ++x)
                line = line || shot.pixelColor(x, midY) == view.thresholdColor();
            QVERIFY2(line, qPrintable(QStringLiteral("no T line at x %1 in plot %2").arg(tx).arg(k)));
            QVERIFY(shot.pixelColor(px(tx) + 8, midY) == background);

            // The spike: a bar through the middle of its plot, nothing at that height elsewhere.
            const double spikeX = view.xOfDisparity((spikeBin + 0.5) * maxDisparity / 64);
            const QColor atSpike = shot.pixelColor(px(spikeX), midY);
            if (k == window) {
                const QColor expected = aboveT ? DisparityHistogram::aboveColor() : view.barColor();
                QVERIFY2(atSpike == expected, qPrintable(describe(atSpike, expected)));
            } else {
                QVERIFY2(atSpike == background, qPrintable(describe(atSpike, background)));
            }
            // The low bins next to it still show, at the bottom of the plot.
            const QColor low = shot.pixelColor(px(view.xOfDisparity(5 * maxDisparity / 64)), px(plot.bottom()) - 1);
            QVERIFY2(low != background, qPrintable(low.name()));
        }
    }

    void histogramPlotsAreStackedInOrder()
    {
        DisparityHistogram view;
        view.resize(300, 200);
        QVERIFY(view.plotRect(LeftWindow).bottom() < view.plotRect(CenterWindow).top());
        QVERIFY(view.plotRect(CenterWindow).bottom() < view.plotRect(RightWindow).top());
        QVERIFY(view.plotRect(RightWindow).bottom() < view.height() - QFontMetrics(view.font()).height());
        QVERIFY(view.plotRect(LeftWindow).height() > 20.0);
    }

    // ---- SuggestionTimeline ------------------------------------------------------------------

    void timelineShowsChanges_data()
    {
        QTest::addColumn<Direction>("first");
        QTest::addColumn<Direction>("second");
        QTest::newRow("left, left, right: one colour, split by a gap") << Direction::Left << Direction::Right;
        QTest::newRow("left, left, forward") << Direction::Left << Direction::Forward;
        QTest::newRow("forward, forward, turn around") << Direction::Forward << Direction::Rotate;
        QTest::newRow("forward, forward, stop (nothing known)") << Direction::Forward << Direction::Stop;
    }

    void timelineShowsChanges()
    {
        QFETCH(Direction, first);
        QFETCH(Direction, second);
        SuggestionTimeline timeline;
        timeline.resize(500, timeline.sizeHint().height());
        timeline.setSpan(4s);
        timeline.addSample(0, multiOnly(first));
        timeline.addSample(1000, multiOnly(first));
        timeline.addSample(2000, multiOnly(second));
        QCOMPARE(timeline.sampleCount(), 3);
        const QImage shot = timeline.grab().toImage();

        const QRectF strip = timeline.stripRect(DecisionMethod::Multi);
        const int y = px(strip.top()) + 1; // above the arrows
        const auto at = [&](qint64 t) { return shot.pixelColor(px(timeline.xOfTime(t)), y); };
        QVERIFY2(at(500) == directionColor(first), qPrintable(describe(at(500), directionColor(first))));
        QVERIFY2(at(1500) == directionColor(second), qPrintable(describe(at(1500), directionColor(second))));
        QVERIFY2(at(1950) == directionColor(second), "the newest sample reaches 'now'");
        const QColor base = timeline.palette().color(QPalette::Base);
        QVERIFY2(shot.pixelColor(static_cast<int>(std::round(timeline.xOfTime(1000))), y) == base,
                 "a change of direction is split by a gap");
        QVERIFY2(at(-1000) == base, "before the first sample there is no data");
        QVERIFY(std::abs(timeline.xOfTime(2000) - strip.right()) < 1e-9); // now at the right

        // The other rows are independent: mean stayed forward all along.
        const int meanY = px(timeline.stripRect(DecisionMethod::Mean).top()) + 1;
        QVERIFY(shot.pixelColor(px(timeline.xOfTime(1500)), meanY) == directionColor(Direction::Forward));
    }

    void timelineStopHasItsOwnColourAndSign()
    {
        SuggestionTimeline timeline;
        timeline.resize(500, timeline.sizeHint().height());
        timeline.setSpan(4s);
        for (qint64 t = 0; t <= 3000; t += 250)
            timeline.addSample(t, multiOnly(Direction::Stop));
        const QImage shot = timeline.grab().toImage();
        const QRectF strip = timeline.stripRect(DecisionMethod::Multi);
        const QColor stop = directionColor(Direction::Stop);
        for (Direction other : {Direction::Forward, Direction::Left, Direction::Rotate})
            QVERIFY(stop != directionColor(other));
        QVERIFY2(shot.pixelColor(px(timeline.xOfTime(1000)), px(strip.top()) + 1) == stop,
                 qPrintable(describe(shot.pixelColor(px(timeline.xOfTime(1000)), px(strip.top()) + 1), stop)));
        // The square is drawn light on the dark purple, so that it can be read.
        int light = 0;
        for (int y = px(strip.top()) + 1; y < px(strip.bottom()); ++y) {
            for (int x = px(timeline.xOfTime(0)) + 1; x < px(strip.right()); ++x)
                light += shot.pixelColor(x, y).lightness() > 200;
        }
        QVERIFY2(light > 4, qPrintable(QString::number(light)));
    }

    void timelineDropsSamplesBeyondTheSpan()
    {
        SuggestionTimeline timeline;
        timeline.resize(500, timeline.sizeHint().height());
        QVERIFY(timeline.span() == 20s);
        timeline.setSpan(4s);
        const QColor rotate = directionColor(Direction::Rotate);
        timeline.addSample(0, multiOnly(Direction::Forward));
        timeline.addSample(500, multiOnly(Direction::Rotate));
        qint64 t = 750;
        for (; t <= 3000; t += 250)
            timeline.addSample(t, multiOnly(Direction::Forward));
        QVERIFY2(anyPixel(timeline.grab().toImage(), timeline.stripRect(DecisionMethod::Multi), rotate),
                 "the turn-around at 0.5 s shows while in view");
        for (; t <= 10000; t += 250)
            timeline.addSample(t, multiOnly(Direction::Forward));
        QVERIFY2(timeline.sampleCount() <= 4000 / 250 + 2, qPrintable(QString::number(timeline.sampleCount())));
        const QImage shot = timeline.grab().toImage();
        for (DecisionMethod m : {DecisionMethod::Mean, DecisionMethod::Threshold, DecisionMethod::Multi})
            QVERIFY(!anyPixel(shot, timeline.stripRect(m), rotate));

        // A shorter span drops more; time going backwards (a replay restarted) starts over.
        timeline.setSpan(1s);
        QVERIFY(timeline.sampleCount() <= 1000 / 250 + 2);
        timeline.addSample(100, multiOnly(Direction::Left));
        QCOMPARE(timeline.sampleCount(), 1);
        timeline.clear();
        QCOMPARE(timeline.sampleCount(), 0);
    }

    void timelineHighlightsTheSelectedMethod_data()
    {
        QTest::addColumn<int>("method");
        QTest::newRow("mean") << int(DecisionMethod::Mean);
        QTest::newRow("threshold") << int(DecisionMethod::Threshold);
        QTest::newRow("multi (the default)") << int(DecisionMethod::Multi);
    }

    void timelineHighlightsTheSelectedMethod()
    {
        QFETCH(int, method);
        const auto selected = static_cast<DecisionMethod>(method);
        SuggestionTimeline timeline;
        timeline.resize(500, timeline.sizeHint().height());
        timeline.addSample(0, multiOnly(Direction::Forward));
        timeline.setSelectedMethod(selected);
        QVERIFY(timeline.selectedMethod() == selected);
        const QImage shot = timeline.grab().toImage();
        const QColor highlight = timeline.palette().color(QPalette::Highlight);
        for (DecisionMethod m : {DecisionMethod::Mean, DecisionMethod::Threshold, DecisionMethod::Multi}) {
            const QRectF row = timeline.rowRect(m);
            const int y = px(row.center().y());
            bool framed = false;
            for (int x = px(row.left()); x <= px(row.left()) + 3; ++x)
                framed = framed || shot.pixelColor(x, y) == highlight;
            QVERIFY2(framed == (m == selected), qPrintable(QStringLiteral("row %1").arg(int(m))));
        }
    }

    // ---- WindowStatsPanel --------------------------------------------------------------------

    void statisticsMarkUnknownWindows()
    {
        FrameReport report;
        report.parameters.minKnown = 0.25;
        report.decision.stats.windows = windowColumns(300);
        for (WindowStats &w : report.decision.stats.windows) {
            w.pixels = 12000;
            w.valid = 12000;
        }
        report.decision.stats.windows[LeftWindow].valid = 1440;
        report.decision.stats.windows[LeftWindow].blind = 9000;
        report.decision.summaries[LeftWindow] = WindowSummary{1.5, 0.0, 0, 0.12, true};
        report.decision.summaries[CenterWindow] = WindowSummary{40.0, 0.05, 600, 0.9, false};
        report.decision.summaries[RightWindow] = WindowSummary{30.0, 0.0, 0, 1.0, false};
        WindowStatsPanel panel;
        panel.setReport(report);
        const auto text = [&](const char *name) {
            const auto *l = panel.findChild<QLabel *>(QString::fromLatin1(name));
            return l ? l->text() : QStringLiteral("<no label %1>").arg(QLatin1String(name));
        };
        const auto enabled = [&](const char *name) {
            const auto *w = panel.findChild<QWidget *>(QString::fromLatin1(name));
            return w && w->isEnabled();
        };
        const auto disabled = [&](const char *name) {
            const auto *w = panel.findChild<QWidget *>(QString::fromLatin1(name));
            return w && !w->isEnabled();
        };

        QVERIFY2(text("leftTitle").contains(QLatin1String("unknown 12 %")), qPrintable(text("leftTitle")));
        QVERIFY2(panel.findChild<QLabel *>(QStringLiteral("leftTitle"))->toolTip().contains(QLatin1String("min-known 25 %")),
                 "the tooltip names the limit");
        QVERIFY(disabled("leftMean")); // greyed: no method reads it
        QVERIFY(disabled("leftFraction") && enabled("centerFraction"));
        QCOMPARE(text("leftValid"), QStringLiteral("12 %\n75 % blind")); // still two lines
        QVERIFY2(text("centerTitle").contains(QLatin1String("known 90 %")), qPrintable(text("centerTitle")));
        QVERIFY2(text("rightTitle").contains(QLatin1String("known 100 %")), qPrintable(text("rightTitle")));
        for (const char *title : {"centerTitle", "rightTitle"})
            QVERIFY2(!text(title).contains(QLatin1String("unknown")), qPrintable(text(title)));
        QVERIFY(enabled("centerMean"));

        // The next frame sees the left window again: the marks go.
        report.decision.summaries[LeftWindow] = WindowSummary{1.5, 0.0, 0, 0.3, false};
        panel.setReport(report);
        QVERIFY2(text("leftTitle").contains(QLatin1String("known 30 %")), qPrintable(text("leftTitle")));
        QVERIFY(!text("leftTitle").contains(QLatin1String("unknown")));
        QVERIFY(enabled("leftMean"));

        // An infinite mean (exclude, nothing valid) with min-known 0 is not called unknown.
        report.parameters.minKnown = 0.0;
        report.decision.summaries[LeftWindow] = WindowSummary{std::numeric_limits<double>::infinity(), 1.0, 0, 0.0, false};
        panel.setReport(report);
        QVERIFY(!text("leftTitle").contains(QLatin1String("unknown")));
        QVERIFY(!text("leftMean").contains(QLatin1String("unknown")));
    }

    // Beside the statistics: each window's floor share and the mount the frame used (SPEC 4b).
    void statisticsShowTheFloorAndTheMount()
    {
        FrameReport report;
        report.decision.stats.windows = windowColumns(300);
        for (WindowStats &w : report.decision.stats.windows) {
            w.pixels = 1000;
            w.valid = 900;
            w.floor = 400;
        }
        WindowStatsPanel panel;
        const auto text = [&](const char *name) {
            const auto *l = panel.findChild<QLabel *>(QString::fromLatin1(name));
            return l ? l->text() : QStringLiteral("<no label %1>").arg(QLatin1String(name));
        };
        panel.setReport(report);
        QCOMPARE(text("centerFloor"), QStringLiteral("40 %"));
        QVERIFY2(text("groundLine").contains(QLatin1String("off")), qPrintable(text("groundLine")));

        report.decision.ground.mode = GroundMode::Fit;
        report.decision.ground.mount = CameraMount{0.312, 24.46};
        report.decision.ground.fitted = true;
        panel.setReport(report);
        QVERIFY2(text("groundLine").contains(QLatin1String("fitted")) && text("groundLine").contains(QLatin1String("0.31 m"))
                     && text("groundLine").contains(QStringLiteral("24.5°")),
                 qPrintable(text("groundLine")));
        report.decision.ground.fitted = false;
        panel.setReport(report);
        QVERIFY2(text("groundLine").contains(QLatin1String("Fit failed")), qPrintable(text("groundLine")));
        report.decision.ground.mode = GroundMode::Model;
        report.decision.ground.mount.reset();
        report.decision.ground.unavailable = "--ground model needs a calibration (--calibration)";
        panel.setReport(report);
        QVERIFY2(text("groundLine").contains(QLatin1String("unavailable")), qPrintable(text("groundLine")));
        QVERIFY(panel.findChild<QLabel *>(QStringLiteral("groundLine"))->toolTip().contains(QLatin1String("--calibration")));
    }

    void knownShareNeverRoundsUpToTheLimit()
    {
        QCOMPARE(knownShareText(0.2499), QStringLiteral("24 %"));
        QCOMPARE(knownShareText(0.29), QStringLiteral("29 %")); // 100 * 0.29 is 28.999...
        QCOMPARE(knownShareText(0.0), QStringLiteral("0 %"));
        QCOMPARE(knownShareText(1.0), QStringLiteral("100 %"));
    }

    void fractionBarOfAnUnknownWindowIsGrey()
    {
        FractionBar bar;
        bar.resize(200, 40);
        bar.setValues(0.10, 0.20); // would go
        bar.setEnabled(false);
        const QImage shot = bar.grab().toImage();
        const QColor fill = shot.pixelColor(px(bar.barRect().left() + 3), 4);
        QVERIFY2(fill == unknownWindowColor(), qPrintable(describe(fill, unknownWindowColor())));
    }

    // ---- SweepPlot ---------------------------------------------------------------------------

    void sweepPlotCountsStops()
    {
        std::vector<SweepCount> counts(2);
        counts[0].label = "min-known=0";
        counts[0].counts = {10, 0, 0, 0, 0};
        counts[1].label = "min-known=0.5";
        counts[1].counts = {2, 0, 0, 0, 8};
        const QSize size(1000, 560);
        const QImage plot = renderSweepPlot(counts, QStringLiteral("stops"), size);
        const QColor stop = directionColor(Direction::Stop);
        int inBars = 0, inLegend = 0;
        for (int y = 0; y < size.height(); ++y) {
            for (int x = 0; x < size.width(); ++x) {
                if (near(plot.pixelColor(x, y), stop, 3))
                    (x > size.width() - 170 ? inLegend : inBars) += 1;
            }
        }
        QVERIFY2(inBars > 1000, qPrintable(QString::number(inBars)));     // the second bar's top
        QVERIFY2(inLegend >= 16 * 16, qPrintable(QString::number(inLegend))); // its swatch, inside its outline
    }

    // Every direction in its own colour from the one table, in the bars and in the legend;
    // left and right were once one orange.
    void sweepPlotShowsEveryDirectionInItsColour()
    {
        std::vector<SweepCount> counts(3);
        counts[0] = {"T=60", {3, 2, 2, 0, 0}};
        counts[1] = {"T=90", {1, 3, 2, 1, 0}};
        counts[2] = {"T=120", {0, 1, 1, 3, 2}};
        const QSize size(1000, 560);
        const QImage plot = renderSweepPlot(counts, QStringLiteral("directions"), size);
        for (Direction d : {Direction::Forward, Direction::Left, Direction::Right, Direction::Rotate, Direction::Stop}) {
            int inBars = 0, inLegend = 0;
            for (int y = 0; y < size.height(); ++y) {
                for (int x = 0; x < size.width(); ++x) {
                    if (plot.pixelColor(x, y) == directionColor(d))
                        (x > size.width() - 170 ? inLegend : inBars) += 1;
                }
            }
            QVERIFY2(inBars > 500, qPrintable(directionLabel(d) + QStringLiteral(": %1").arg(inBars)));
            QVERIFY2(inLegend >= 16 * 16, qPrintable(directionLabel(d) + QStringLiteral(": %1").arg(inLegend)));
        }
        QVERIFY(directionColor(Direction::Left) != directionColor(Direction::Right));
    }
};

QTEST_MAIN(TestInsightWidgets)
#include "tst_insightwidgets.moc"
