// The three decision methods on window summaries (SPEC section 4), with the paper's numbers.
#include "core/decision/Decision.h"

#include <QTest>

#include <limits>

using namespace stereoavoid;

namespace {

std::array<WindowSummary, kWindowCount> summaries(std::array<double, 3> means, std::array<double, 3> fractions)
{
    return {WindowSummary{means[0], fractions[0]}, WindowSummary{means[1], fractions[1]},
            WindowSummary{means[2], fractions[2]}};
}

constexpr double kInf = std::numeric_limits<double>::infinity();

QString name(Direction d) { return QString::fromLatin1(toString(d).data()); }

} // namespace

class TestDecision : public QObject
{
    Q_OBJECT

private slots:
    void paperFigures_data()
    {
        QTest::addColumn<QList<double>>("means");
        QTest::addColumn<QList<double>>("fractions");
        QTest::addColumn<QString>("mean");
        QTest::addColumn<QString>("threshold");
        QTest::addColumn<QString>("multi");
        QTest::newRow("figure 3: smallest mean on the right")
            << QList<double>{78.7, 79.2, 44.5} << QList<double>{0.0, 0.0, 0.0} << "right"
            << "forward" << "forward";
        // The paper gives no side counts for figure 4: here the sides are more blocked than the center.
        QTest::newRow("figure 4: 10,037 of 61,880 center pixels above T is under 20 %")
            << QList<double>{66.8, 80.2, 61.5} << QList<double>{0.25, 10037.0 / 61880.0, 0.3} << "right"
            << "forward" << "forward";
        QTest::newRow("figure 5: 54,493 of 61,880 above T; every window blocked")
            << QList<double>{143.1, 165.8, 128.9} << QList<double>{0.9, 54493.0 / 61880.0, 0.8}
            << "right" << "right" << "rotate";
    }

    void paperFigures()
    {
        QFETCH(QList<double>, means);
        QFETCH(QList<double>, fractions);
        const Decisions d = decide(summaries({means[0], means[1], means[2]}, {fractions[0], fractions[1], fractions[2]}), 0.20);
        QTEST(name(d.mean), "mean");
        QTEST(name(d.threshold), "threshold");
        QTEST(name(d.multi), "multi");
    }

    void ties_data()
    {
        QTest::addColumn<QList<double>>("means");
        QTest::addColumn<QList<double>>("fractions");
        QTest::addColumn<QString>("mean");
        QTest::addColumn<QString>("threshold");
        QTest::addColumn<QString>("multi");
        QTest::newRow("all equal: forward everywhere")
            << QList<double>{50, 50, 50} << QList<double>{0.1, 0.1, 0.1} << "forward" << "forward"
            << "forward";
        QTest::newRow("center ties the left for the minimum: center")
            << QList<double>{40, 40, 60} << QList<double>{0.1, 0.1, 0.3} << "forward" << "forward"
            << "forward";
        QTest::newRow("center ties the right for the minimum: center")
            << QList<double>{60, 40, 40} << QList<double>{0.3, 0.1, 0.1} << "forward" << "forward"
            << "forward";
        QTest::newRow("left ties the right below the center: left")
            << QList<double>{40, 60, 40} << QList<double>{0.1, 0.5, 0.1} << "left" << "left"
            << "left";
        QTest::newRow("center blocked, sides equal by mean: left")
            << QList<double>{70, 90, 70} << QList<double>{0.3, 0.6, 0.3} << "left" << "left"
            << "rotate";
        QTest::newRow("fraction exactly r is blocked (strictly below r goes)")
            << QList<double>{70, 60, 80} << QList<double>{0.2, 0.2, 0.2} << "forward" << "left"
            << "rotate";
        QTest::newRow("unknown windows (mean +inf) lose to any known one")
            << QList<double>{kInf, kInf, 90} << QList<double>{1.0, 1.0, 0.5} << "right" << "right"
            << "rotate";
        QTest::newRow("everything unknown: mean ties at +inf, center")
            << QList<double>{kInf, kInf, kInf} << QList<double>{1.0, 1.0, 1.0} << "forward"
            << "left" << "rotate";
        QTest::newRow("multi picks the window with the fewest pixels above T, not the smallest mean")
            << QList<double>{30, 50, 20} << QList<double>{0.15, 0.25, 0.18} << "right" << "right"
            << "left";
    }

    void ties()
    {
        QFETCH(QList<double>, means);
        QFETCH(QList<double>, fractions);
        const Decisions d = decide(summaries({means[0], means[1], means[2]}, {fractions[0], fractions[1], fractions[2]}), 0.20);
        QTEST(name(d.mean), "mean");
        QTEST(name(d.threshold), "threshold");
        QTEST(name(d.multi), "multi");
    }

    // SPEC 4a: an unknown window (too little of it matched) is never an outcome.
    void knownShareGuard_data()
    {
        QTest::addColumn<QList<double>>("means");
        QTest::addColumn<QList<double>>("fractions");
        QTest::addColumn<QList<bool>>("unknown");
        QTest::addColumn<QString>("mean");
        QTest::addColumn<QString>("threshold");
        QTest::addColumn<QString>("multi");
        QTest::newRow("all three unknown: stop, whatever the numbers say")
            << QList<double>{0, 0, 0} << QList<double>{0, 0, 0} << QList<bool>{true, true, true} << "stop" << "stop"
            << "stop";
        QTest::newRow("blind left window reads mean 0 and count 0: never left")
            << QList<double>{0, 60, 40} << QList<double>{0, 0.1, 0.05} << QList<bool>{true, false, false} << "right"
            << "forward" << "right";
        QTest::newRow("one side unknown, center blocked: the known side")
            << QList<double>{80, 90, 0} << QList<double>{0.1, 0.5, 0} << QList<bool>{false, false, true} << "left"
            << "left" << "left";
        QTest::newRow("center unknown: threshold steers to the known side with the smaller mean")
            << QList<double>{50, 0, 30} << QList<double>{0.1, 0, 0.1} << QList<bool>{false, true, false} << "right"
            << "right" << "left";
        QTest::newRow("center unknown, sides blocked: multi rotates")
            << QList<double>{150, 0, 140} << QList<double>{0.5, 0, 0.6} << QList<bool>{false, true, false} << "right"
            << "right" << "rotate";
        QTest::newRow("both sides unknown, center blocked: threshold rotates")
            << QList<double>{0, 150, 0} << QList<double>{0, 0.6, 0} << QList<bool>{true, false, true} << "forward"
            << "rotate" << "rotate";
        QTest::newRow("both sides unknown, center clear: forward")
            << QList<double>{0, 40, 0} << QList<double>{0, 0.05, 0} << QList<bool>{true, false, true} << "forward"
            << "forward" << "forward";
        QTest::newRow("only the center unknown and nothing blocked: the tie goes left, not to the center")
            << QList<double>{20, 0, 20} << QList<double>{0.0, 0.0, 0.0} << QList<bool>{false, true, false} << "left"
            << "left" << "left";
    }

    void knownShareGuard()
    {
        QFETCH(QList<double>, means);
        QFETCH(QList<double>, fractions);
        QFETCH(QList<bool>, unknown);
        auto windows = summaries({means[0], means[1], means[2]}, {fractions[0], fractions[1], fractions[2]});
        for (int k = 0; k < kWindowCount; ++k) {
            windows[k].unknown = unknown[k];
            windows[k].known = unknown[k] ? 0.0 : 1.0;
        }
        const Decisions d = decide(windows, 0.20);
        QTEST(name(d.mean), "mean");
        QTEST(name(d.threshold), "threshold");
        QTEST(name(d.multi), "multi");
    }

    // min-known marks a window unknown strictly below it; 0 marks none (the paper's behaviour).
    void knownShareThreshold()
    {
        WindowStats w;
        w.pixels = 100;
        w.valid = 25;
        QCOMPARE(knownShare(w), 0.25);
        QVERIFY(!summarize(w, InvalidPolicy::Zero, 255.0, 0.25).unknown);
        QVERIFY(summarize(w, InvalidPolicy::Zero, 255.0, 0.26).unknown);
        w.valid = 0;
        QVERIFY(!summarize(w, InvalidPolicy::Zero, 255.0, 0.0).unknown);
        QCOMPARE(summarize(w, InvalidPolicy::Zero, 255.0, 0.0).known, 0.0);
        WindowStats empty;
        QCOMPARE(knownShare(empty), 1.0);
    }

    void selectedMethodIsTheSuggestion()
    {
        FrameStats stats;
        stats.windows = windowColumns(9);
        for (auto &w : stats.windows) {
            w.pixels = 100;
            w.valid = 100;
        }
        stats.windows[LeftWindow].sum = 1000;   // mean 10
        stats.windows[CenterWindow].sum = 5000; // mean 50
        stats.windows[RightWindow].sum = 3000;  // mean 30
        stats.windows[CenterWindow].above = 30; // center blocked at r = 0.2
        DecisionParameters p;
        p.method = DecisionMethod::Mean;
        QCOMPARE(name(evaluate(stats, p).suggestion), QStringLiteral("left"));
        p.method = DecisionMethod::Threshold;
        QCOMPARE(name(evaluate(stats, p).suggestion), QStringLiteral("left"));
        p.method = DecisionMethod::Multi;
        QCOMPARE(name(evaluate(stats, p).suggestion), QStringLiteral("left")); // left and right both 0: left
        p.rate = 0.5;
        QCOMPARE(name(evaluate(stats, p).decisions.threshold), QStringLiteral("forward"));
    }

    void names()
    {
        for (Direction d : {Direction::Forward, Direction::Left, Direction::Right, Direction::Rotate, Direction::Stop})
            QVERIFY(directionFromString(toString(d)) == d);
        QCOMPARE(name(Direction::Stop), QStringLiteral("stop"));
        QCOMPARE(name(Direction::Rotate), QStringLiteral("rotate"));
        QVERIFY(decisionMethodFromString("multi") == DecisionMethod::Multi);
        QVERIFY(invalidPolicyFromString("obstacle") == InvalidPolicy::Obstacle);
        QVERIFY(!decisionMethodFromString("Mean"));
    }
};

QTEST_APPLESS_MAIN(TestDecision)
#include "tst_decision.moc"
