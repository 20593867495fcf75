// The teleoperation link shared by the window and headless runs: hysteresis on fed results, the
// watchdog's stop and recovery, datagrams on loopback, bad targets; and the nearest obstacle of a
// window.
#include "core/decision/NearestObstacle.h"
#include "core/teleop/SuggestionLink.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QTest>
#include <QUdpSocket>

#include <cmath>
#include <limits>

using namespace stereoavoid;

namespace {

FrameResult frameSuggesting(long long sequence, Direction raw, std::int64_t timestampMs)
{
    FrameResult f;
    f.report.frame = sequence;
    f.report.decision.suggestion = raw;
    f.report.parameters.method = DecisionMethod::Mean;
    f.captureTimestampUs = timestampMs * 1000;
    return f;
}

QList<QJsonObject> receive(QUdpSocket &socket)
{
    QList<QJsonObject> out;
    while (socket.hasPendingDatagrams()) {
        QByteArray datagram(int(socket.pendingDatagramSize()), '\0');
        socket.readDatagram(datagram.data(), datagram.size());
        QJsonParseError error;
        out << QJsonDocument::fromJson(datagram, &error).object();
        if (error.error != QJsonParseError::NoError)
            out.back() = QJsonObject{{"unparsable", QString::fromUtf8(datagram)}};
    }
    return out;
}

} // namespace

class TestSuggestionLink : public QObject
{
    Q_OBJECT

private slots:
    void holdsAndReportsRawAndHeld()
    {
        SuggestionLink link;
        link.setOptions(TeleopOptions{StabilizerOptions{2, 0}, 0});
        QSignalSpy changed(&link, &SuggestionLink::stateChanged);
        const Direction raws[] = {Direction::Left, Direction::Forward, Direction::Left, Direction::Forward,
                                  Direction::Forward, Direction::Forward};
        const Direction helds[] = {Direction::Left, Direction::Left, Direction::Left, Direction::Left,
                                   Direction::Forward, Direction::Forward};
        for (int i = 0; i < 6; ++i) {
            link.feed(frameSuggesting(i, raws[i], 100 * i), 5.0);
            QCOMPARE(link.state().sequence, i);
            QVERIFY(link.state().raw == raws[i]);
            QVERIFY2(link.state().held == helds[i], qPrintable(QString::number(i)));
            QVERIFY(!link.state().stopped);
        }
        QCOMPARE(changed.count(), 6);
        QVERIFY(link.state().method == DecisionMethod::Mean);

        // A new source starts over: nothing held, and the first frame is held at once.
        link.reset();
        QCOMPARE(link.state().sequence, -1);
        QVERIFY(!link.state().held && !link.state().raw);
        link.feed(frameSuggesting(0, Direction::Right, 0), 5.0);
        QVERIFY(link.state().held == Direction::Right);
    }

    // SPEC/issue: switching method shows that method's outcome at once, even with a hold.
    void aMethodSwitchIsHeldAtOnce()
    {
        SuggestionLink link;
        link.setOptions(TeleopOptions{StabilizerOptions{3, 0}, 0});
        link.feed(frameSuggesting(0, Direction::Forward, 0), 5.0);
        link.feed(frameSuggesting(1, Direction::Forward, 100), 5.0);
        QVERIFY(link.state().held == Direction::Forward);
        FrameResult redecided = frameSuggesting(1, Direction::Left, 100);
        redecided.report.parameters.method = DecisionMethod::Threshold;
        link.switchMethod(redecided);
        QVERIFY(link.state().held == Direction::Left);
        QVERIFY(link.state().raw == Direction::Left);
        QVERIFY(link.state().method == DecisionMethod::Threshold);
        QCOMPARE(link.state().sequence, 1); // not a fresh frame
        // The next fresh results go through the hysteresis again.
        link.feed(frameSuggesting(2, Direction::Right, 200), 5.0);
        QVERIFY(link.state().held == Direction::Left);
    }

    void theWatchdogStopsAndRecovers()
    {
        SuggestionLink link;
        link.setOptions(TeleopOptions{StabilizerOptions{}, 80});
        QSignalSpy fired(&link, &SuggestionLink::watchdogFired);
        link.feed(frameSuggesting(0, Direction::Forward, 0), 5.0);
        QVERIFY(!link.state().stopped);
        // The source stalls: no result comes.
        QTRY_COMPARE_WITH_TIMEOUT(fired.count(), 1, 5000);
        QVERIFY(link.state().stopped);
        QVERIFY2(link.state().reason.startsWith(QLatin1String("no fresh result for ")), qPrintable(link.state().reason));
        QTest::qWait(250);
        QCOMPARE(fired.count(), 1); // once per stall, not at every check
        // Results return: it recovers by itself.
        link.feed(frameSuggesting(1, Direction::Left, 400), 5.0);
        QVERIFY(!link.state().stopped);
        QVERIFY(link.state().reason.isEmpty());
        QVERIFY(link.state().held == Direction::Left);
        // Switching the watchdog off lifts a stop at once.
        QTRY_COMPARE_WITH_TIMEOUT(fired.count(), 2, 5000);
        link.setOptions(TeleopOptions{});
        QVERIFY(!link.state().stopped);
    }

    void datagramsOnLoopback()
    {
        QUdpSocket receiver;
        QVERIFY(receiver.bind(QHostAddress::LocalHost, 0));
        SuggestionLink link;
        link.setOptions(TeleopOptions{StabilizerOptions{3, 0}, 100});
        QVERIFY(!link.isStreaming());
        const std::string target = "127.0.0.1:" + std::to_string(receiver.localPort());
        QVERIFY(link.startStreaming(target));
        QVERIFY(link.isStreaming());
        QCOMPARE(link.target(), target);

        link.feed(frameSuggesting(7, Direction::Forward, 0), 12.5);
        link.feed(frameSuggesting(8, Direction::Left, 50), 12.5);
        link.feed(frameSuggesting(9, Direction::Rotate, 100), 12.5);
        QSignalSpy fired(&link, &SuggestionLink::watchdogFired);
        QTRY_COMPARE_WITH_TIMEOUT(fired.count(), 1, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(receiver.hasPendingDatagrams(), 2000);
        QTest::qWait(50);
        const QList<QJsonObject> got = receive(receiver);
        QCOMPARE(got.size(), 4);
        QCOMPARE(link.datagramsSent(), 4);
        QCOMPARE(got[0]["sequence"].toInt(), 7);
        QCOMPARE(got[0]["suggestion"].toString(), QStringLiteral("forward"));
        QCOMPARE(got[0]["latency_ms"].toDouble(), 12.5);
        // Raw and held both travel: the left is not held yet.
        QCOMPARE(got[1]["raw"].toString(), QStringLiteral("left"));
        QCOMPARE(got[1]["suggestion"].toString(), QStringLiteral("forward"));
        // Turning around is sent at once, whatever the hold.
        QCOMPARE(got[2]["suggestion"].toString(), QStringLiteral("rotate"));
        QCOMPARE(got[3]["suggestion"].toString(), QStringLiteral("stop"));
        QVERIFY(got[3]["reason"].toString().contains(QLatin1String("no fresh result")));
        QCOMPARE(got[3]["sequence"].toInt(), 9); // the last frame there was

        link.stopStreaming();
        QVERIFY(!link.isStreaming());
        link.feed(frameSuggesting(10, Direction::Forward, 150), 12.5);
        QTest::qWait(50);
        QVERIFY(!receiver.hasPendingDatagrams());
    }

    void aBadTargetLeavesTheStreamAsItWas()
    {
        SuggestionLink link;
        const auto noPort = link.startStreaming("127.0.0.1");
        QVERIFY(!noPort);
        QVERIFY2(noPort.error().find("'127.0.0.1' is not HOST:PORT") != std::string::npos, noPort.error().c_str());
        QVERIFY(!link.isStreaming());
        QVERIFY(link.startStreaming("127.0.0.1:5600"));
        QVERIFY(!link.startStreaming("127.0.0.1:70000"));
        QVERIFY(link.isStreaming());
        QCOMPARE(link.target(), std::string("127.0.0.1:5600"));
    }

    void nearestObstacleOfAWindow()
    {
        // 30x10 map: centre window columns 10..19. Background 5 px, a small object at 40 px,
        // one false match at 90 px, and unknown pixels.
        DisparityMap map;
        map.pixels = cv::Mat1f(10, 30, 5.0f);
        for (int y = 2; y < 6; ++y)
            for (int x = 12; x < 16; ++x)
                map.pixels(y, x) = 40.0f; // 16 of the 100 centre pixels
        map.pixels(8, 18) = 90.0f;
        map.pixels(0, 10) = std::numeric_limits<float>::quiet_NaN();
        const FrameStats stats = computeWindowStats(map, 20.0, Band{0.0, 1.0});
        QCOMPARE(stats.windows[CenterWindow].valid, 99);

        // 1 % of 99 valid pixels: the largest value, the false match.
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, 0.01, 10), 90.0);
        // 5 %: five pixels at or above it, the object.
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, 0.05, 10), 40.0);
        // 50 %: the background.
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, 0.5, 10), 5.0);
        QCOMPARE(*nearestObstacleDisparity(map, stats, LeftWindow, 0.05, 10), 5.0);
        // Too few valid pixels, or no such window: nothing.
        QVERIFY(!nearestObstacleDisparity(map, stats, CenterWindow, 0.05, 100));
        QVERIFY(!nearestObstacleDisparity(map, stats, 3));
        map.pixels.setTo(std::numeric_limits<float>::quiet_NaN());
        QVERIFY(!nearestObstacleDisparity(map, stats, CenterWindow, 0.05, 1));
    }
};

QTEST_GUILESS_MAIN(TestSuggestionLink)
#include "tst_suggestionlink.moc"
