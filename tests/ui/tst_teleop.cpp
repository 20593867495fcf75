// Teleoperation in the window, offscreen: the panel (stream off by default, a bad target, the
// hold and the watchdog reaching the link, what the robot was last told), the suggestion widget's
// held and stop states (the operator's, the watchdog's and the decision's, SPEC 4a), the
// teleoperation view's texts, unknown windows, STOP button and way out, the saved watchdog, and
// the whole path on the bundled sample: datagrams on loopback, STOP when the operator pauses,
// the operator's STOP latched by Escape in the view and repeated, the nearest obstacle in metres.
#include "core/decision/NearestObstacle.h"
#include "core/pipeline/Pipeline.h"
#include "ui/DirectionStyle.h"
#include "ui/MainWindow.h"
#include "ui/StopButton.h"
#include "ui/SuggestionWidget.h"
#include "ui/TeleopPanel.h"
#include "ui/TeleopView.h"
#include "ui/UiSettings.h"

#include <QCheckBox>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QSettings>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTest>
#include <QUdpSocket>

using namespace stereoavoid;

namespace {

// A pixel of the stop sign: stop's colour of the direction palette.
bool isStopSign(const QColor &c)
{
    const QColor stop = directionColor(Direction::Stop);
    return std::abs(c.red() - stop.red()) <= 12 && std::abs(c.green() - stop.green()) <= 12
           && std::abs(c.blue() - stop.blue()) <= 12;
}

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

// The link's clock, scripted: the test says what time it is.
struct ScriptedClock {
    std::int64_t now = 1000;
    TeleopClock clock()
    {
        return TeleopClock{[this] { return now; }, [this] { return 1'700'000'000'000 + now; }};
    }
};

// Every datagram waiting on the socket, parsed.
QList<QJsonObject> readAll(QUdpSocket &receiver)
{
    QList<QJsonObject> all;
    while (receiver.hasPendingDatagrams()) {
        QByteArray d(int(receiver.pendingDatagramSize()), '\0');
        receiver.readDatagram(d.data(), d.size());
        all << QJsonDocument::fromJson(d).object();
    }
    return all;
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
        panel.setOptions(TeleopOptions{StabilizerOptions{2, 0}, 750});
        QCOMPARE(child<QSpinBox>(panel, "holdFrames")->value(), 2);
        QCOMPARE(child<QSpinBox>(panel, "staleMs")->value(), 750);
        QCOMPARE(link.options().staleMs, 750);
    }

    // SPEC 5: the watchdog is always on, 50 to 10000 ms, 500 by default; no value turns it off.
    void theWatchdogIsAlwaysOn()
    {
        SuggestionLink link;
        TeleopPanel panel(link);
        auto *stale = child<QSpinBox>(panel, "staleMs");
        QCOMPARE(stale->value(), 500);
        QCOMPARE(link.options().staleMs, 500);
        QCOMPARE(stale->minimum(), 50);
        QCOMPARE(stale->maximum(), 10000);
        QVERIFY(stale->specialValueText().isEmpty());
        stale->setValue(0);
        QCOMPARE(stale->text(), QStringLiteral("50 ms")); // the least there is, never "off"
        QCOMPARE(link.options().staleMs, 50);

        // From outside: 0 (what "off" used to be) is the default, the rest is clamped.
        panel.setOptions(TeleopOptions{StabilizerOptions{}, 0});
        QCOMPARE(link.options().staleMs, 500);
        panel.setOptions(TeleopOptions{StabilizerOptions{}, 20});
        QCOMPARE(link.options().staleMs, 50);
        panel.setOptions(TeleopOptions{StabilizerOptions{}, 60000});
        QCOMPARE(link.options().staleMs, 10000);
        QCOMPARE(stale->value(), 10000);
    }

    void thePanelSaysWhatTheRobotWasLastTold()
    {
        ScriptedClock clock;
        SuggestionLink link(nullptr, clock.clock());
        TeleopPanel panel(link);
        panel.setClock(clock.clock());
        QCOMPARE(panel.robotToldText(), QStringLiteral("Not sending"));
        QCOMPARE(panel.statusText(), QStringLiteral("Not sending"));

        QUdpSocket receiver;
        QVERIFY(receiver.bind(QHostAddress::LocalHost, 0));
        QVERIFY(panel.startStreaming(QStringLiteral("127.0.0.1:%1").arg(receiver.localPort())));
        QCOMPARE(panel.robotToldText(), QStringLiteral("Robot told: nothing yet"));

        link.setOperatorStop(true); // stop at once
        const QString first = QStringLiteral("Robot told: STOP (operator) \u00b7 datagram 1 \u00b7 0.00 s ago");
        QCOMPARE(panel.robotToldText(), first);
        QVERIFY2(panel.statusText().contains(first), qPrintable(panel.statusText()));
        QVERIFY2(panel.statusText().contains(QLatin1String("STOP: operator STOP")), qPrintable(panel.statusText()));

        // The age grows while nothing new goes out, on screen too.
        clock.now += 80;
        QTRY_VERIFY2(panel.statusText().contains(QStringLiteral("datagram 1 \u00b7 0.08 s ago")), qPrintable(panel.statusText()));
        // The stop repeats: the next datagram, just sent.
        clock.now += 20;
        link.tick();
        QCOMPARE(panel.robotToldText(), QStringLiteral("Robot told: STOP (operator) \u00b7 datagram 2 \u00b7 0.00 s ago"));
        QVERIFY2(panel.statusText().contains(QStringLiteral("datagram 2 \u00b7 0.00 s ago")), qPrintable(panel.statusText()));
        QTRY_VERIFY(receiver.hasPendingDatagrams());

        link.setOperatorStop(false);
        QVERIFY(!panel.statusText().contains(QLatin1String("operator STOP")));
        panel.stopStreaming();
        QCOMPARE(panel.robotToldText(), QStringLiteral("Not sending"));
        QCOMPARE(panel.statusText(), QStringLiteral("Not sending"));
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
        // The stop sign is painted: stop's colour in the middle of the symbol.
        const QImage shot = widget.grab().toImage();
        const QColor middle = shot.pixelColor(shot.width() / 2 - 40, shot.height() / 3);
        QVERIFY2(isStopSign(middle), qPrintable(middle.name()));
    }

    void theOperatorsStopShowsAsStop()
    {
        SuggestionWidget widget;
        widget.resize(300, 260);
        widget.setDecisions(Decisions{Direction::Forward, Direction::Forward, Direction::Forward}, DecisionMethod::Multi);
        TeleopState state;
        state.raw = Direction::Forward;
        state.held = Direction::Forward;
        widget.setTeleopState(state);
        QVERIFY(!widget.showsStopSign());

        state.operatorStop = true;
        state.reason = QStringLiteral("operator STOP");
        widget.setTeleopState(state);
        QVERIFY(widget.isStopped());
        QVERIFY(widget.isOperatorStopped());
        QVERIFY(widget.showsStopSign());
        QCOMPARE(widget.caption(), QStringLiteral("STOP: operator STOP"));
        const QImage shot = widget.grab().toImage();
        const QColor middle = shot.pixelColor(shot.width() / 2 - 40, shot.height() / 3);
        QVERIFY2(isStopSign(middle), qPrintable(middle.name()));

        // With the watchdog stopped as well, the operator's reason is the one shown.
        state.stopped = true;
        widget.setTeleopState(state);
        QCOMPARE(widget.caption(), QStringLiteral("STOP: operator STOP"));
    }

    void theViewHasAStopButtonAndItsOwnWayOut()
    {
        TeleopView view;
        view.resize(900, 560);
        QImage grey(300, 200, QImage::Format_Grayscale8);
        grey.fill(128);
        view.setFrame(grey, reportSuggesting(Direction::Forward));
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        StopButton *stop = view.stopButton();
        QVERIFY(stop->isVisible());
        QVERIFY(view.rect().contains(stop->geometry()));
        QCOMPARE(stop->text(), StopButton::freeText());
        QCOMPARE(stop->text(), QStringLiteral("STOP (Esc)"));

        QSignalSpy stops(&view, &TeleopView::stopRequested);
        QSignalSpy releases(&view, &TeleopView::releaseRequested);
        QTest::mouseClick(stop, Qt::LeftButton);
        QCOMPARE(stops.count(), 1);
        QCOMPARE(releases.count(), 0);
        // Escape asks for the STOP too (here, with no window around it, through the view itself)
        // and never leaves.
        QTest::keyClick(&view, Qt::Key_Escape);
        QCOMPARE(stops.count(), 2);
        QVERIFY(view.isVisible());

        TeleopState latched;
        latched.operatorStop = true;
        latched.reason = QStringLiteral("operator STOP");
        view.setTeleopState(latched);
        QCOMPARE(view.suggestionText(), QStringLiteral("STOP"));
        QCOMPARE(view.stopReason(), QStringLiteral("operator STOP"));
        QCOMPARE(stop->text(), QStringLiteral("STOPPED \u2013 release (Ctrl+R)"));
        QTest::mouseClick(stop, Qt::LeftButton); // latched: a click asks for the release
        QCOMPARE(releases.count(), 1);
        QCOMPARE(stops.count(), 2);
        const QImage shot = view.grab().toImage();
        const QColor sign = shot.pixelColor(900 - 135, 560 / 3 - 80);
        QVERIFY2(isStopSign(sign), qPrintable(sign.name()));

        // Leave, and Ctrl+T, close it.
        QVERIFY(view.leaveButton()->isVisible());
        QCOMPARE(view.leaveButton()->text(), QStringLiteral("Leave (Ctrl+T)"));
        QSignalSpy closed(&view, &TeleopView::closed);
        QTest::mouseClick(view.leaveButton(), Qt::LeftButton);
        QVERIFY(!view.isVisible());
        QCOMPARE(closed.count(), 1);
        view.show();
        view.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&view));
        QTest::keyClick(&view, Qt::Key_T, Qt::ControlModifier);
        QVERIFY(!view.isVisible());
    }

    void aStopDecisionShowsTheStopSignWithItsReason()
    {
        SuggestionWidget widget;
        widget.resize(300, 260);
        const auto signIsUp = [&] {
            const QImage shot = widget.grab().toImage();
            const QColor middle = shot.pixelColor(shot.width() / 2 - 40, shot.height() / 3);
            return isStopSign(middle);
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
        QVERIFY2(isStopSign(sign), qPrintable(sign.name()));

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
        QVERIFY2(isStopSign(sign), qPrintable(sign.name()));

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
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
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

        // One datagram per fresh frame, parseable, its held suggestion the link's. The stream
        // was on before the first frame: the watchdog's stops may come first.
        QByteArray datagram;
        QJsonObject first;
        while (!first.contains("raw")) {
            QTRY_VERIFY_WITH_TIMEOUT(receiver.hasPendingDatagrams(), 5000);
            datagram.resize(int(receiver.pendingDatagramSize()));
            receiver.readDatagram(datagram.data(), datagram.size());
            first = QJsonDocument::fromJson(datagram).object();
            QVERIFY2(first.contains("suggestion") && first.contains("datagram"), datagram.constData());
            if (!first.contains("raw"))
                QCOMPARE(first["suggestion"].toString(), QStringLiteral("stop"));
        }
        QVERIFY2(first["windows"].isArray(), datagram.constData());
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

        // Escape in the view latches the operator's STOP: the view stays, says STOP and why, and
        // "stop" goes out again and again while fresh results keep coming.
        QVERIFY(QTest::qWaitForWindowActive(view));
        readAll(receiver);
        QTest::keyClick(view, Qt::Key_Escape);
        QVERIFY(view->isVisible());
        QVERIFY(window.suggestionLink().operatorStop());
        QCOMPARE(view->suggestionText(), QStringLiteral("STOP"));
        QCOMPARE(view->stopReason(), QStringLiteral("operator STOP"));
        QCOMPARE(view->stopButton()->text(), StopButton::latchedText());
        QCOMPARE(window.stopButton()->text(), StopButton::latchedText());
        QCOMPARE(window.suggestionWidget()->caption(), QStringLiteral("STOP: operator STOP"));
        QVERIFY2(window.teleopPanel()->statusText().contains(QLatin1String("Robot told: STOP (operator)")),
                 qPrintable(window.teleopPanel()->statusText()));
        QList<QJsonObject> stops;
        const long long framesAtStop = window.framesShown();
        QTRY_VERIFY_WITH_TIMEOUT((stops << readAll(receiver), stops.size() >= 3 && window.framesShown() > framesAtStop), 5000);
        long long previous = -1;
        for (const QJsonObject &d : stops) {
            QCOMPARE(d["suggestion"].toString(), QStringLiteral("stop")); // fresh results never end it
            QCOMPARE(d["reason"].toString(), QStringLiteral("operator STOP"));
            QVERIFY(d["datagram"].toInteger() > previous);
            previous = d["datagram"].toInteger();
        }
        // Escape again does not release it.
        QTest::keyClick(view, Qt::Key_Escape);
        QVERIFY(window.suggestionLink().operatorStop());

        // Ctrl+T leaves the view; Ctrl+R releases the STOP.
        QTest::keyClick(view, Qt::Key_T, Qt::ControlModifier);
        QVERIFY(!view->isVisible());
        QVERIFY(window.suggestionLink().operatorStop());
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QTest::keyClick(&window, Qt::Key_R, Qt::ControlModifier);
        QVERIFY(!window.suggestionLink().operatorStop());
        QCOMPARE(window.stopButton()->text(), StopButton::freeText());
        QTRY_VERIFY_WITH_TIMEOUT(!window.suggestionWidget()->isStopped(), 10000);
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

    // A watchdog saved by an older version (0: off) or out of range is read as one that is on.
    void aSavedWatchdogIsReadIntoItsRange_data()
    {
        QTest::addColumn<QVariant>("saved");
        QTest::addColumn<qlonglong>("restored");
        QTest::newRow("0, the old off: the default") << QVariant(0) << 500LL;
        QTest::newRow("negative: the default") << QVariant(-5) << 500LL;
        QTest::newRow("not a number: the default") << QVariant(QStringLiteral("soon")) << 500LL;
        QTest::newRow("below 50: 50") << QVariant(20) << 50LL;
        QTest::newRow("in range: as saved") << QVariant(1250) << 1250LL;
        QTest::newRow("above 10000: 10000") << QVariant(60000) << 10000LL;
    }

    void aSavedWatchdogIsReadIntoItsRange()
    {
        QFETCH(QVariant, saved);
        QFETCH(qlonglong, restored);
        QSettings().setValue(UiSettings::kStaleMs, saved);
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        QCOMPARE(qlonglong(window.suggestionLink().options().staleMs), restored);
        QCOMPARE(qlonglong(child<QSpinBox>(*window.teleopPanel(), "staleMs")->value()), restored);
        QSettings().remove(UiSettings::kStaleMs);
    }
};

QTEST_MAIN(TestTeleop)
#include "tst_teleop.moc"
