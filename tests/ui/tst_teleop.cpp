// Teleoperation in the window, offscreen: the panel (stream off by default, a bad target, the
// hold and the watchdog reaching the link), the suggestion widget's held and stop states (the
// watchdog's and the decision's, SPEC 4a), the teleoperation view's texts and unknown windows, and the whole path on the bundled sample: datagrams on loopback,
// STOP when the operator pauses with a watchdog set, the nearest obstacle in metres.
#include "core/decision/NearestObstacle.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"
#include "ui/SuggestionWidget.h"
#include "ui/TeleopPanel.h"
#include "ui/TeleopView.h"

#include <QCheckBox>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTest>
#include <QUdpSocket>

using namespace stereoavoid;

namespace {

template <typename T>
T *child(const QObject &parent, const char *name)
{
    return parent.findChild<T *>(QString::fromLatin1(name));
}

FrameReport reportSuggesting(Direction d, double threshold = 60.0)
{
    FrameReport r;
    r.frame = 3;
    r.decision.suggestion = d;
    r.decision.decisions = Decisions{d, d, d};
    r.parameters.method = DecisionMethod::Multi;
    r.parameters.threshold = threshold;
    r.decision.stats.width = 300;
    r.decision.stats.height = 200;
    r.decision.stats.rows = RowRange{20, 180};
    r.decision.stats.windows = windowColumns(300);
    return r;
}

} // namespace

class TestTeleop : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName(QStringLiteral("StereoAvoidTeleopTests"));
        QSettings().clear();
    }

    void thePanelDrivesTheLink()
    {
        SuggestionLink link;
        TeleopPanel panel(link);
        auto *send = child<QCheckBox>(panel, "udpEnabled");
        QVERIFY(!send->isChecked()); // off by default
        QVERIFY(!link.isStreaming());
        QCOMPARE(panel.statusText(), QStringLiteral("Not sending"));

        child<QSpinBox>(panel, "holdFrames")->setValue(4);
        child<QSpinBox>(panel, "holdMs")->setValue(250);
        child<QSpinBox>(panel, "staleMs")->setValue(500);
        QCOMPARE(link.options().hold.holdFrames, 4);
        QCOMPARE(link.options().hold.holdMs, 250);
        QCOMPARE(link.options().staleMs, 500);

        // A target without a port: the box stays off and says why.
        child<QLineEdit>(panel, "udpTarget")->setText(QStringLiteral("robot"));
        send->setChecked(true);
        QVERIFY(!send->isChecked());
        QVERIFY(!link.isStreaming());
        QVERIFY2(panel.statusText().contains(QLatin1String("'robot' is not HOST:PORT")), qPrintable(panel.statusText()));

        QUdpSocket receiver;
        QVERIFY(receiver.bind(QHostAddress::LocalHost, 0));
        child<QLineEdit>(panel, "udpTarget")->setText(QStringLiteral("127.0.0.1:%1").arg(receiver.localPort()));
        send->setChecked(true);
        QVERIFY(link.isStreaming());
        QVERIFY2(panel.statusText().startsWith(QLatin1String("Sending to 127.0.0.1:")), qPrintable(panel.statusText()));
        send->setChecked(false);
        QVERIFY(!link.isStreaming());

        // Options given from outside (the command line) show in the controls.
        panel.setOptions(TeleopOptions{StabilizerOptions{2, 0}, 0});
        QCOMPARE(child<QSpinBox>(panel, "holdFrames")->value(), 2);
        QCOMPARE(child<QSpinBox>(panel, "staleMs")->text(), QStringLiteral("off"));
        QCOMPARE(link.options().staleMs, 0);
    }

    void theSuggestionShowsHeldRawAndStop()
    {
        SuggestionWidget widget;
        widget.resize(300, 260);
        widget.setDecisions(Decisions{Direction::Left, Direction::Left, Direction::Left}, DecisionMethod::Multi);
        QCOMPARE(widget.caption(), QStringLiteral("LEFT"));

        TeleopState state;
        state.raw = Direction::Left;
        state.held = Direction::Forward;
        widget.setTeleopState(state);
        QVERIFY(widget.shownSuggestion() == Direction::Forward);
        QCOMPARE(widget.caption(), QStringLiteral("FORWARD (held; now left)"));

        state.stopped = true;
        state.reason = QStringLiteral("no fresh result for 612 ms");
        widget.setTeleopState(state);
        QVERIFY(widget.isStopped());
        QCOMPARE(widget.caption(), QStringLiteral("STOP: no fresh result for 612 ms"));
        // The stop sign is painted: red in the middle of the symbol.
        const QImage shot = widget.grab().toImage();
        const QColor middle = shot.pixelColor(shot.width() / 2 - 40, shot.height() / 3);
        QVERIFY2(middle.red() > 150 && middle.green() < 80, qPrintable(middle.name()));
    }

    void aStopDecisionShowsTheStopSignWithItsReason()
    {
        SuggestionWidget widget;
        widget.resize(300, 260);
        const auto signIsUp = [&] {
            const QImage shot = widget.grab().toImage();
            const QColor middle = shot.pixelColor(shot.width() / 2 - 40, shot.height() / 3);
            return middle.red() > 150 && middle.green() < 80;
        };
        widget.setDecisions(Decisions{Direction::Left, Direction::Left, Direction::Left}, DecisionMethod::Multi);
        QVERIFY(!widget.showsStopSign());
        QVERIFY(!signIsUp());

        widget.setDecisions(Decisions{Direction::Stop, Direction::Stop, Direction::Stop}, DecisionMethod::Multi);
        QVERIFY(!widget.isStopped()); // not the watchdog
        QVERIFY(widget.showsStopSign());
        QCOMPARE(widget.caption(), QStringLiteral("STOP: nothing is known in any window"));
        QVERIFY(signIsUp()); // the watchdog's sign, the same pixels

        // A hold keeps them apart either way; the large symbol is what the robot is told.
        TeleopState state;
        state.raw = Direction::Stop;
        state.held = Direction::Forward;
        widget.setTeleopState(state);
        QCOMPARE(widget.caption(), QStringLiteral("FORWARD (held; now stop)"));
        QVERIFY(!widget.showsStopSign());
        QVERIFY(!signIsUp());
        widget.setDecisions(Decisions{Direction::Left, Direction::Left, Direction::Left}, DecisionMethod::Multi);
        state.raw = Direction::Left;
        state.held = Direction::Stop;
        widget.setTeleopState(state);
        QCOMPARE(widget.caption(), QStringLiteral("STOP (held; now left)"));
        QVERIFY(signIsUp());

        // The watchdog's reason wins over the decision's.
        state.stopped = true;
        state.reason = QStringLiteral("no fresh result for 612 ms");
        widget.setTeleopState(state);
        QCOMPARE(widget.caption(), QStringLiteral("STOP: no fresh result for 612 ms"));
    }

    void theViewShowsAStopDecisionAndUnknownWindows()
    {
        TeleopView view;
        view.resize(900, 560);
        QImage black(300, 200, QImage::Format_Grayscale8);
        black.fill(0);
        // Inside the left window, away from its outline (the image spans x 12..618, y 61..465).
        const auto litInLeftWindow = [&] {
            const QImage shot = view.grab().toImage();
            int lit = 0;
            for (int y = 150; y < 400; y += 2) {
                for (int x = 40; x < 180; x += 2)
                    lit += shot.pixelColor(x, y).lightness() > 40;
            }
            return lit;
        };
        view.setFrame(black, reportSuggesting(Direction::Forward));
        QCOMPARE(litInLeftWindow(), 0);
        QVERIFY(view.stopReason().isEmpty());

        FrameReport stop = reportSuggesting(Direction::Stop);
        for (WindowSummary &s : stop.decision.summaries) {
            s.known = 0.05;
            s.unknown = true;
        }
        view.setFrame(black, stop);
        QCOMPARE(view.suggestionText(), QStringLiteral("STOP"));
        QCOMPARE(view.stopReason(), QStringLiteral("nothing is known in any window"));
        QVERIFY2(litInLeftWindow() > 100, qPrintable(QString::number(litInLeftWindow()))); // hatched
        const QImage shot = view.grab().toImage();
        const QColor sign = shot.pixelColor(900 - 135, 560 / 3 - 80); // where the watchdog's sign is
        QVERIFY2(sign.red() > 150 && sign.green() < 80, qPrintable(sign.name()));

        // The watchdog's reason replaces it.
        TeleopState watchdog;
        watchdog.stopped = true;
        watchdog.reason = QStringLiteral("no fresh result for 500 ms");
        view.setTeleopState(watchdog);
        QCOMPARE(view.stopReason(), QStringLiteral("no fresh result for 500 ms"));
    }

    void theViewSaysWhatIsAhead()
    {
        TeleopView view;
        view.resize(900, 560);
        QCOMPARE(view.suggestionText(), QStringLiteral("waiting for the first frame"));
        QVERIFY(view.distanceText().isEmpty());

        QImage reference(300, 200, QImage::Format_Grayscale8);
        reference.fill(128);
        view.setFrame(reference, reportSuggesting(Direction::Right));
        view.setNearestObstacle(72.0, 0.82);
        QCOMPARE(view.suggestionText(), QStringLiteral("RIGHT"));
        QCOMPARE(view.distanceText(), QStringLiteral("Nearest in the centre window: 0.82 m"));
        QVERIFY(view.obstacleAhead()); // 72 px > T = 60 px

        view.setNearestObstacle(30.0, std::nullopt);
        QCOMPARE(view.distanceText(), QStringLiteral("Nearest in the centre window: disparity 30 px (no calibration for metres)"));
        QVERIFY(!view.obstacleAhead());
        view.setNearestObstacle(std::nullopt, std::nullopt);
        QCOMPARE(view.distanceText(), QStringLiteral("Centre window: too little matched to tell"));

        TeleopState stop;
        stop.stopped = true;
        stop.reason = QStringLiteral("no fresh result for 500 ms");
        view.setTeleopState(stop);
        QCOMPARE(view.suggestionText(), QStringLiteral("STOP"));
        const QImage shot = view.grab().toImage();
        QCOMPARE(shot.size(), QSize(900, 560));
        // Wide: the suggestion column on the right holds the red stop sign.
        const QColor sign = shot.pixelColor(900 - 135, 560 / 3 - 80); // above the word
        QVERIFY2(sign.red() > 150 && sign.green() < 80, qPrintable(sign.name()));

        view.clear(QStringLiteral("waiting for the first frame"));
        QVERIFY(view.distanceText().isEmpty());
    }

    void theWindowStreamsStopsAndShowsTheDistance()
    {
        QUdpSocket receiver;
        QVERIFY(receiver.bind(QHostAddress::LocalHost, 0));
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        QVERIFY(!window.suggestionLink().isStreaming()); // off by default
        QVERIFY(window.teleopPanel()->startStreaming(QStringLiteral("127.0.0.1:%1").arg(receiver.localPort())));
        window.teleopPanel()->setOptions(TeleopOptions{StabilizerOptions{}, 300});

        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        sample.loop = true;
        sample.framesPerSecond = 10.0;
        QVERIFY(window.openSource(sample));
        QVERIFY(window.calibration().has_value());
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 3, 20000);

        // One datagram per fresh frame, parseable, its held suggestion the link's.
        QTRY_VERIFY_WITH_TIMEOUT(receiver.hasPendingDatagrams(), 5000);
        QByteArray datagram(int(receiver.pendingDatagramSize()), '\0');
        receiver.readDatagram(datagram.data(), datagram.size());
        const QJsonObject first = QJsonDocument::fromJson(datagram).object();
        QVERIFY2(first.contains("suggestion") && first.contains("raw") && first["windows"].isArray(), datagram.constData());
        QVERIFY(window.suggestionLink().datagramsSent() >= 1);

        // The teleoperation view, full screen, with the centre window's nearest obstacle in metres.
        TeleopView *view = window.openTeleopView();
        QVERIFY(view->isFullScreen());
        const long long shown = window.framesShown();
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() > shown, 10000);
        const PipelineResult &result = *window.shownResult();
        const auto nearest = nearestObstacleDisparity(result.frame.disparity, result.frame.report.decision.stats, CenterWindow);
        QVERIFY(nearest && *nearest > 0.0);
        const QString expected = QStringLiteral("Nearest in the centre window: %1 m").arg(window.calibration()->depthOf(*nearest), 0, 'f', 2);
        QTRY_COMPARE_WITH_TIMEOUT(view->distanceText(), expected, 5000);
        QVERIFY(view->suggestionText() != QLatin1String("STOP"));

        // Paused, no fresh result comes: STOP in the window, the view and the stream, then back.
        pipeline.pause();
        QTRY_VERIFY_WITH_TIMEOUT(window.suggestionWidget()->isStopped(), 5000);
        QCOMPARE(view->suggestionText(), QStringLiteral("STOP"));
        bool stopSent = false;
        QTRY_VERIFY_WITH_TIMEOUT(receiver.hasPendingDatagrams(), 2000);
        while (receiver.hasPendingDatagrams()) {
            QByteArray d(int(receiver.pendingDatagramSize()), '\0');
            receiver.readDatagram(d.data(), d.size());
            stopSent = stopSent || QJsonDocument::fromJson(d).object()["suggestion"].toString() == QLatin1String("stop");
        }
        QVERIFY(stopSent);
        pipeline.resume();
        QTRY_VERIFY_WITH_TIMEOUT(!window.suggestionWidget()->isStopped(), 10000);
        QTRY_VERIFY_WITH_TIMEOUT(view->suggestionText() != QLatin1String("STOP"), 5000);

        // Esc leaves the view.
        QTest::keyClick(view, Qt::Key_Escape);
        QVERIFY(!view->isVisible());
        pipeline.stop();
    }

    void theHoldAndWatchdogAreRememberedButNotTheStream()
    {
        {
            Pipeline pipeline;
            MainWindow window(pipeline, Settings{});
            window.teleopPanel()->setOptions(TeleopOptions{StabilizerOptions{5, 400}, 750});
            QVERIFY(window.teleopPanel()->startStreaming(QStringLiteral("127.0.0.1:5601")));
            window.close();
        }
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        const TeleopOptions restored = window.suggestionLink().options();
        QCOMPARE(restored.hold.holdFrames, 5);
        QCOMPARE(restored.hold.holdMs, 400);
        QCOMPARE(restored.staleMs, 750);
        QCOMPARE(window.teleopPanel()->target(), QStringLiteral("127.0.0.1:5601"));
        QVERIFY(!window.suggestionLink().isStreaming()); // off at every start
        QVERIFY(!child<QCheckBox>(*window.teleopPanel(), "udpEnabled")->isChecked());
    }
};

QTEST_MAIN(TestTeleop)
#include "tst_teleop.moc"
