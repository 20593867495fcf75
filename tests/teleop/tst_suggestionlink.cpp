// The teleoperation link shared by the window and headless runs: hysteresis on fed results, the
// watchdog's stop and recovery, datagrams on loopback, bad targets; and the nearest obstacle of a
// window.
#include "core/decision/NearestObstacle.h"
#include "core/teleop/SuggestionLink.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QTest>
#include <QDateTime>
#include <QJsonArray>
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

// A scripted clock: the test says what time it is.
struct ScriptedClock {
    std::int64_t now = 0;
    static constexpr std::int64_t kUnixAtZero = 1'800'000'000'000;
    TeleopClock clock()
    {
        return TeleopClock{[this] { return now; }, [this] { return kUnixAtZero + now; }};
    }
};

// A loopback receiver standing in for the robot.
struct Robot {
    QUdpSocket socket;
    QList<QJsonObject> heard;
    std::string address()
    {
        if (socket.state() != QAbstractSocket::BoundState && !socket.bind(QHostAddress::LocalHost, 0))
            return {};
        return "127.0.0.1:" + std::to_string(socket.localPort());
    }
    // Everything sent so far: `count` datagrams, waiting for the kernel to hand them over.
    const QList<QJsonObject> &hear(qsizetype count)
    {
        while (heard.size() < count && (socket.hasPendingDatagrams() || socket.waitForReadyRead(2000)))
            heard << receive(socket);
        return heard;
    }
    QString told(qsizetype i) const { return heard[i]["suggestion"].toString(); }
};

// The link's clock runs in 10 ms steps and the link ticks at each, as its timer would.
void advance(SuggestionLink &link, ScriptedClock &clock, std::int64_t ms)
{
    for (std::int64_t t = 0; t < ms; t += 10) {
        clock.now += 10;
        link.tick();
    }
}

// What the robot was told, one letter per datagram: F L R T(rotate) S(stop).
QString letters(const QList<QJsonObject> &heard)
{
    QString out;
    for (const QJsonObject &o : heard) {
        const QString s = o["suggestion"].toString();
        out += s == QLatin1String("rotate") ? QLatin1Char('T') : s.at(0).toUpper();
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
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{2, 0}}));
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
            QVERIFY(!link.state().stopping());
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
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{3, 0}}));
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

    // SPEC 5: a stream always has a watchdog, 50..10000 ms, 500 by default; 0 is refused.
    void theWatchdogIsAlwaysOn()
    {
        SuggestionLink link;
        QCOMPARE(link.options().staleMs, 500);
        for (std::int64_t refused : {0LL, 49LL, 10001LL, -1LL}) {
            const auto set = link.setOptions(TeleopOptions{StabilizerOptions{}, refused});
            QVERIFY(!set);
            QVERIFY2(set.error().find("allowed: 50 to 10000 ms") != std::string::npos, set.error().c_str());
            QCOMPARE(link.options().staleMs, 500); // as it was
        }
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{}, 50}));
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{}, 10000}));
        QCOMPARE(link.options().staleMs, 10000);
    }

    // A stall: stop when the results are 500 ms old, again every 100 ms (so that one lost
    // datagram does not leave the robot on its last command), until a fresh result.
    void aStallSendsStopEvery100msUntilAFreshResult()
    {
        ScriptedClock clock;
        Robot robot;
        SuggestionLink link(nullptr, clock.clock());
        QVERIFY(link.startStreaming(robot.address()));
        QSignalSpy fired(&link, &SuggestionLink::watchdogFired);
        for (int i = 0; i < 4; ++i) { // a 20 fps source
            link.feed(frameSuggesting(i, Direction::Forward, clock.now), 5.0);
            advance(link, clock, 50);
        }
        // The camera stalls 150 ms after the last result (t = 150): nothing at 499 ms, stop at 500.
        advance(link, clock, 490 - 50);
        QVERIFY(!link.state().stopped);
        advance(link, clock, 10);
        QVERIFY(link.state().stopped);
        QCOMPARE(fired.count(), 1);
        QCOMPARE(link.state().reason, QStringLiteral("no fresh result for 500 ms"));
        // The first stop is lost on the way; the next one comes 100 ms later, and so on.
        advance(link, clock, 450);
        QCOMPARE(fired.count(), 1); // one stall, one firing
        link.feed(frameSuggesting(4, Direction::Left, clock.now), 5.0);
        QVERIFY(!link.state().stopping());
        advance(link, clock, 300);

        const QList<QJsonObject> &heard = robot.hear(4 + 5 + 1);
        QCOMPARE(letters(heard), QStringLiteral("FFFFSSSSSL"));
        for (qsizetype i = 0; i < heard.size(); ++i)
            QCOMPARE(heard[i]["datagram"].toInteger(), i + 1);
        const qint64 firstStop = heard[4]["sent_ms"].toInteger() - ScriptedClock::kUnixAtZero;
        QCOMPARE(firstStop, 650); // last result at 150, stale at 650
        for (qsizetype i = 5; i < 9; ++i) {
            QCOMPARE(heard[i]["sent_ms"].toInteger() - heard[i - 1]["sent_ms"].toInteger(), 100);
            QCOMPARE(heard[i]["reason"].toString(), QStringLiteral("no fresh result for 500 ms"));
            QCOMPARE(heard[i]["sequence"].toInt(), 3); // the last frame there was
            QVERIFY(!heard[i].contains("windows"));
        }
        QCOMPARE(heard[9]["sequence"].toInt(), 4);
        QVERIFY(!heard[9].contains("reason"));
        QCOMPARE(link.datagramsSent(), 10);
        QCOMPARE(link.state().lastSent->datagram, 10);
        QCOMPARE(link.state().lastSent->suggestion, std::string("left"));
    }

    // Results that come in bursts with gaps: each gap over the limit stops, each result recovers.
    void lostResultsStopAndRecoverEachTime()
    {
        ScriptedClock clock;
        Robot robot;
        SuggestionLink link(nullptr, clock.clock());
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{}, 200}));
        QVERIFY(link.startStreaming(robot.address()));
        QSignalSpy fired(&link, &SuggestionLink::watchdogFired);
        // Gaps of 150 (fine), 250 (one stop), 350 (stop and one repeat) ms.
        for (const std::int64_t gap : {150, 250, 350}) {
            link.feed(frameSuggesting(clock.now, Direction::Right, clock.now), 5.0);
            advance(link, clock, gap);
        }
        link.feed(frameSuggesting(clock.now, Direction::Right, clock.now), 5.0);
        QCOMPARE(fired.count(), 2);
        QCOMPARE(letters(robot.hear(7)), QStringLiteral("RRSRSSR"));
    }

    // SPEC 5: a change to rotate or stop is sent at once in a held stream; the way back is held.
    void aRotateInAHeldStreamIsSentAtOnce()
    {
        ScriptedClock clock;
        Robot robot;
        SuggestionLink link(nullptr, clock.clock());
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{3, 0}}));
        QVERIFY(link.startStreaming(robot.address()));
        const QString raw = QStringLiteral("FFLFTFFFFTSF");
        const auto direction = [](QChar c) {
            return c == QLatin1Char('F') ? Direction::Forward
                   : c == QLatin1Char('L') ? Direction::Left
                   : c == QLatin1Char('T') ? Direction::Rotate
                                           : Direction::Stop;
        };
        for (qsizetype i = 0; i < raw.size(); ++i) {
            link.feed(frameSuggesting(i, direction(raw[i]), clock.now), 5.0);
            advance(link, clock, 50);
        }
        // The left is held back; rotate and stop go out with their frame; forward needs 3 frames.
        QCOMPARE(letters(robot.hear(raw.size())), QStringLiteral("FFFFTTTFFTSS"));
    }

    // SPEC 5: the operator's STOP is latched: stop at once and every 100 ms while results keep
    // coming, none of which ends it; after the release the way back is held.
    void operatorStopLatchesUntilReleased()
    {
        ScriptedClock clock;
        Robot robot;
        SuggestionLink link(nullptr, clock.clock());
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{2, 0}}));
        QVERIFY(link.startStreaming(robot.address()));
        long long frame = 0;
        const auto results = [&](int count) {
            for (int i = 0; i < count; ++i) {
                link.feed(frameSuggesting(frame++, Direction::Forward, clock.now), 5.0);
                advance(link, clock, 50);
            }
        };
        results(2);
        link.setOperatorStop(true); // t = 100
        QVERIFY(link.state().operatorStop && link.state().stopping());
        QCOMPARE(link.state().reason, QStringLiteral("operator STOP"));
        results(10); // 500 ms of forward results
        QVERIFY(link.state().operatorStop);
        QCOMPARE(link.state().reason, QStringLiteral("operator STOP"));
        QVERIFY(link.state().raw == Direction::Forward); // still shown to the operator
        link.setOperatorStop(false); // t = 600
        QVERIFY(!link.state().stopping());
        QVERIFY(link.state().held == Direction::Stop);
        results(3);

        const QList<QJsonObject> &heard = robot.hear(2 + 6 + 3);
        // Two forwards, the STOP at once, five repeats up to the release, then the three results
        // after it: the first still stop (held), then forward.
        QCOMPARE(letters(heard), QStringLiteral("FFSSSSSSSFF"));
        QCOMPARE(heard[2]["sent_ms"].toInteger() - ScriptedClock::kUnixAtZero, 100);
        QCOMPARE(heard[2]["reason"].toString(), QStringLiteral("operator STOP"));
        QCOMPARE(heard[6]["sent_ms"].toInteger() - ScriptedClock::kUnixAtZero, 500);
        QCOMPARE(heard[7]["sent_ms"].toInteger() - ScriptedClock::kUnixAtZero, 600);
        QCOMPARE(heard[8]["raw"].toString(), QStringLiteral("forward")); // the first after release: held
        QCOMPARE(heard[8]["suggestion"].toString(), QStringLiteral("stop"));
        QVERIFY(!heard[8].contains("reason"));
        QCOMPARE(heard[9]["suggestion"].toString(), QStringLiteral("forward"));
    }

    // The operator's STOP outlasts a stall, and its release leaves the watchdog's stop in force.
    void releasingStopDuringAStallKeepsTheWatchdogStop()
    {
        ScriptedClock clock;
        SuggestionLink link(nullptr, clock.clock());
        link.feed(frameSuggesting(0, Direction::Forward, 0), 5.0);
        link.setOperatorStop(true);
        advance(link, clock, 600);
        QVERIFY(link.state().stopped);
        QCOMPARE(link.state().reason, QStringLiteral("operator STOP"));
        link.setOperatorStop(false);
        QVERIFY(link.state().stopping());
        QVERIFY(link.state().reason.startsWith(QLatin1String("no fresh result for ")));
        // A new source does not lift it either; its first result does.
        link.reset();
        QVERIFY(link.state().stopping());
        link.feed(frameSuggesting(0, Direction::Left, 700), 5.0);
        QVERIFY(!link.state().stopping());
    }

    // A stream started while the robot must stand says so at once.
    void aNewStreamHearsTheStopAtOnce()
    {
        ScriptedClock clock;
        Robot robot;
        SuggestionLink link(nullptr, clock.clock());
        link.setOperatorStop(true);
        QVERIFY(link.startStreaming(robot.address()));
        QCOMPARE(link.datagramsSent(), 1);
        QCOMPARE(letters(robot.hear(1)), QStringLiteral("S"));
        QCOMPARE(robot.heard[0]["datagram"].toInt(), 1);
        link.stopStreaming();
        QVERIFY(!link.state().lastSent);
    }

    // Turning the stream off, or closing the program, leaves the robot told stop.
    void theLastDatagramOfAStreamIsStop()
    {
        Robot robot;
        {
            ScriptedClock clock;
            SuggestionLink link(nullptr, clock.clock());
            QVERIFY(link.startStreaming(robot.address()));
            link.feed(frameSuggesting(0, Direction::Forward, 0), 5.0);
            link.stopStreaming();
            link.feed(frameSuggesting(1, Direction::Forward, 50), 5.0); // not sent
            QVERIFY(link.startStreaming(robot.address()));
            link.feed(frameSuggesting(2, Direction::Left, 100), 5.0);
        } // destroyed while streaming
        const QList<QJsonObject> &heard = robot.hear(4);
        QCOMPARE(letters(heard), QStringLiteral("FSLS"));
        QCOMPARE(heard[1]["reason"].toString(), QStringLiteral("stream closed"));
        QCOMPARE(heard[3]["reason"].toString(), QStringLiteral("stream closed"));
        QCOMPARE(heard[3]["datagram"].toInt(), 2); // the second of the second stream
        QVERIFY(!robot.socket.waitForReadyRead(50));
    }

    void datagramsOnLoopback()
    {
        Robot robot;
        SuggestionLink link;
        QVERIFY(link.setOptions(TeleopOptions{StabilizerOptions{3, 0}, 100}));
        QVERIFY(!link.isStreaming());
        const std::string target = robot.address();
        QVERIFY(link.startStreaming(target));
        QVERIFY(link.isStreaming());
        QCOMPARE(link.target(), target);

        link.feed(frameSuggesting(7, Direction::Forward, 0), 12.5);
        link.feed(frameSuggesting(8, Direction::Left, 50), 12.5);
        const QList<QJsonObject> &got = robot.hear(2);
        QCOMPARE(got.size(), 2);
        QCOMPARE(got[0]["sequence"].toInt(), 7);
        QCOMPARE(got[0]["datagram"].toInt(), 1);
        QCOMPARE(got[0]["suggestion"].toString(), QStringLiteral("forward"));
        QCOMPARE(got[0]["latency_ms"].toDouble(), 12.5);
        QCOMPARE(got[0]["timestamp_us"].toInteger(), 0);
        QVERIFY(std::abs(got[0]["sent_ms"].toInteger() - QDateTime::currentMSecsSinceEpoch()) < 60000);
        // Raw and held both travel: the left is not held yet.
        QCOMPARE(got[1]["raw"].toString(), QStringLiteral("left"));
        QCOMPARE(got[1]["suggestion"].toString(), QStringLiteral("forward"));
        QCOMPARE(got[1]["windows"].toArray().size(), 3);
        // The real clock and timer: the watchdog fires by itself.
        QSignalSpy fired(&link, &SuggestionLink::watchdogFired);
        QTRY_COMPARE_WITH_TIMEOUT(fired.count(), 1, 5000);

        link.stopStreaming();
        QVERIFY(!link.isStreaming());
        robot.heard.clear();
        while (robot.socket.hasPendingDatagrams())
            receive(robot.socket);
        link.feed(frameSuggesting(10, Direction::Forward, 150), 12.5);
        QVERIFY(!robot.socket.waitForReadyRead(100));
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
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, {}, 0.01, 10), 90.0);
        // 5 %: five pixels at or above it, the object.
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, {}, 0.05, 10), 40.0);
        // 50 %: the background.
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, {}, 0.5, 10), 5.0);
        QCOMPARE(*nearestObstacleDisparity(map, stats, LeftWindow, {}, 0.05, 10), 5.0);
        // Too few valid pixels, or no such window: nothing.
        QVERIFY(!nearestObstacleDisparity(map, stats, CenterWindow, {}, 0.05, 100));
        QVERIFY(!nearestObstacleDisparity(map, stats, 3));
        // Floor is not an obstacle: with row 8 seeing the floor at 90 px, the false match there
        // is floor, and the object is the nearest thing.
        FloorProfile floor;
        floor.disparity.assign(10, std::numeric_limits<float>::quiet_NaN());
        floor.disparity[8] = 89.0f;
        floor.tolerance = 3.0f;
        QCOMPARE(*nearestObstacleDisparity(map, stats, CenterWindow, floor, 0.01, 10), 40.0);
        map.pixels.setTo(std::numeric_limits<float>::quiet_NaN());
        QVERIFY(!nearestObstacleDisparity(map, stats, CenterWindow, {}, 0.05, 1));
    }
};

QTEST_GUILESS_MAIN(TestSuggestionLink)
#include "tst_suggestionlink.moc"
