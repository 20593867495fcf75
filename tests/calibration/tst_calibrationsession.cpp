// The calibration session without widgets, on real chessboard pairs (a Bumblebee2 and OpenCV's
// sample set): each pair's verdict, the rule that drops a collected view a kept pair already
// has, the coverage of the image, and the calibration job on the worker with its stale results.
// It links io for a folder's pairs (addFolderPairs) and readImage.
#include "core/calibration/CalibrationSession.h"
#include "core/io/CalibrationFolder.h"
#include "core/io/ImagePairReader.h"

#include <QSignalSpy>
#include <QTest>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <thread>

using namespace stereoavoid;

namespace {

const std::string kBumblebee = STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard";
const std::string kOpenCv = STEREOAVOID_TESTS_DATA "/opencv-chessboard";
const std::string kScene = STEREOAVOID_TEST_DATA "/bumblebee2/chair01"; // no board in it
const ChessboardSpec kBumblebeeBoard{cv::Size(6, 4), 0.030};
const ChessboardSpec kOpenCvBoard{cv::Size(9, 6), 0.025};
constexpr int kTimeoutMs = 60000;
constexpr double kBaselineTolerance = 0.02; // relative, against the Bumblebee2's 120 mm

LiveStereoFrame frame(const std::string &left, const std::string &right, long long sequence)
{
    return {cv::imread(left), cv::imread(right), sequence};
}

// Bumblebee2 pair NN ("01" to "11").
LiveStereoFrame bumblebee(const char *number, long long sequence = -1)
{
    return frame(kBumblebee + "/left" + number + ".jpg", kBumblebee + "/right" + number + ".jpg", sequence);
}

LiveStereoFrame scene(long long sequence = -1)
{
    return frame(kScene + "_left.jpg", kScene + "_right.jpg", sequence);
}

bool contains(const std::string &text, const char *part)
{
    return text.find(part) != std::string::npos;
}

// A board of 2x2 inner corners whose outline is the square from (x, y), side long.
PairOutcome squareBoard(float x, float y, float side, ImageSize size)
{
    PairOutcome p;
    p.used = true;
    p.imageSize = size;
    p.leftCorners = {{x, y}, {x + side, y}, {x, y + side}, {x + side, y + side}};
    p.rightCorners = p.leftCorners;
    return p;
}

} // namespace

class TestCalibrationSession : public QObject
{
    Q_OBJECT

private slots:
    void folderVerdicts()
    {
        CalibrationSession session;
        session.setBoard(kBumblebeeBoard);
        QSignalSpy added(&session, &CalibrationSession::pairAdded);
        QSignalSpy detected(&session, &CalibrationSession::pairDetected);
        const auto count = addFolderPairs(session, kBumblebee);
        QVERIFY2(count, count ? "" : count.error().c_str());
        QCOMPARE(*count, 11);
        QCOMPARE(added.count(), 11);
        QVERIFY(session.isBusy());
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        QCOMPARE(detected.count(), 11);
        QCOMPARE(session.acceptedCount(), 11);
        for (int i = 0; i < session.pairCount(); ++i) {
            const CalibrationPair &p = session.pair(i);
            QVERIFY2(p.outcome && p.outcome->used, p.name.c_str());
            QCOMPARE(p.outcome->leftCorners.size(), std::size_t(24));
            QVERIFY(!p.left.empty() && !p.right.empty()); // read on the worker, kept for the calibration
            QCOMPARE(p.outcome->left, p.leftPath);
        }
        QCOMPARE(session.pair(0).name, std::string("01"));
        // The 6x4 board looks the same turned by half a turn: pair 11 came in the opposite order.
        QVERIFY(session.pair(10).outcome->reordered);

        // OpenCV's set with its 9x6 board.
        CalibrationSession opencv;
        opencv.setBoard(kOpenCvBoard);
        QCOMPARE(addFolderPairs(opencv, kOpenCv).value_or(0), 13);
        QTRY_VERIFY_WITH_TIMEOUT(!opencv.isBusy(), kTimeoutMs);
        for (int i = 0; i < opencv.pairCount(); ++i) {
            const PairOutcome &o = *opencv.pair(i).outcome;
            qInfo("OpenCV %s: %s", o.name.c_str(), o.used ? "used" : o.rejectedBecause.c_str());
        }
        QVERIFY2(opencv.acceptedCount() >= 10, qPrintable(QString::number(opencv.acceptedCount())));

        // A folder without pairs adds none and says why.
        const auto none = addFolderPairs(opencv, STEREOAVOID_TESTS_DATA "/middlebury-venus");
        QVERIFY(!none);
        QVERIFY2(contains(none.error(), "middlebury-venus: no stereo pairs"), none.error().c_str());
        QCOMPARE(opencv.pairCount(), 13);
    }

    void pairVerdicts_data()
    {
        QTest::addColumn<QString>("left");
        QTest::addColumn<QString>("right");
        QTest::addColumn<QSize>("board");
        QTest::addColumn<bool>("used");
        QTest::addColumn<QString>("reason");
        const QString bb = QString::fromStdString(kBumblebee), cv = QString::fromStdString(kOpenCv);
        const QString chair = QString::fromStdString(kScene);
        QTest::newRow("Bumblebee2 pair 03: used") << bb + "/left03.jpg" << bb + "/right03.jpg" << QSize(6, 4) << true << QString();
        QTest::newRow("the sample scene: no board")
            << chair + "_left.jpg" << chair + "_right.jpg" << QSize(6, 4) << false
            << QStringLiteral("no 6x4 board found in either image");
        QTest::newRow("board left, scene right") << bb + "/left03.jpg" << chair + "_right.jpg" << QSize(6, 4) << false
                                                 << QStringLiteral("board found in the left image only");
        QTest::newRow("OpenCV pair 01 with the cameras swapped") << cv + "/right01.jpg" << cv + "/left01.jpg" << QSize(9, 6)
                                                                 << false << QStringLiteral("swapped");
        QTest::newRow("a file that is not there") << bb + "/left99.jpg" << bb + "/right99.jpg" << QSize(6, 4) << false
                                                  << QStringLiteral("left99.jpg");
    }

    void pairVerdicts()
    {
        QFETCH(QString, left);
        QFETCH(QString, right);
        QFETCH(QSize, board);
        QFETCH(bool, used);
        QFETCH(QString, reason);
        CalibrationSession session;
        session.setBoard({cv::Size(board.width(), board.height()), 0.03});
        session.addFiles("pair", left.toStdString(), right.toStdString(), readImage);
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        const PairOutcome &o = *session.pair(0).outcome;
        QCOMPARE(o.used, used);
        QCOMPARE(session.acceptedCount(), used ? 1 : 0);
        QVERIFY2(QString::fromStdString(o.rejectedBecause).contains(reason), o.rejectedBecause.c_str());
        QCOMPARE(o.rejectedBecause.empty(), used);
    }

    void sameViewWithinThreePercentOfTheWidth()
    {
        const LiveStereoFrame f = bumblebee("01");
        const PairOutcome o = detectChessboardPair(f.left, f.right, kBumblebeeBoard.innerCorners, "01");
        QVERIFY(o.used);
        QCOMPARE(o.imageSize.width, 640);
        const auto shifted = [&](float dx) {
            PairOutcome s = o;
            for (cv::Point2f &c : s.leftCorners)
                c.x += dx;
            return s;
        };
        QVERIFY(sameView(o, o));
        QVERIFY(sameView(o, shifted(0.02f * 640)));  // 12.8 px: the board has not moved
        QVERIFY(!sameView(o, shifted(0.04f * 640))); // 25.6 px: a new view
        QVERIFY(!sameView(o, shifted(-0.04f * 640)));
        PairOutcome fewer = o;
        fewer.leftCorners.pop_back();
        QVERIFY(!sameView(o, fewer));
        QVERIFY(!sameView(PairOutcome{}, o)); // no board: no view
        // Two real views of the Bumblebee2 set differ.
        const LiveStereoFrame g = bumblebee("02");
        QVERIFY(!sameView(o, detectChessboardPair(g.left, g.right, kBumblebeeBoard.innerCorners, "02")));
    }

    void collectionKeepsNewViewsOnly()
    {
        CalibrationSession session;
        session.setBoard(kBumblebeeBoard);
        QSignalSpy dropped(&session, &CalibrationSession::pairDropped);
        QSignalSpy voided(&session, &CalibrationSession::outcomeVoided);
        const auto settle = [&] { return QTest::qWaitFor([&] { return !session.isBusy(); }, kTimeoutMs); };

        QVERIFY(session.collect(bumblebee("01", 0)));
        QVERIFY(!session.collect(bumblebee("02", 1))); // busy: one frame at a time
        QVERIFY(settle());
        QCOMPARE(session.pairCount(), 1);
        QCOMPARE(session.pair(0).name, std::string("live 1 (frame 0)"));
        QVERIFY(session.pair(0).automatic);

        QVERIFY(!session.collect(bumblebee("01", 0))); // the frame already taken
        QVERIFY(!session.collect(LiveStereoFrame{cv::Mat(), cv::Mat(), 7}));

        QVERIFY(session.collect(scene(1))); // no board: dropped
        QVERIFY(settle());
        QCOMPARE(session.pairCount(), 1);
        QCOMPARE(session.droppedCount(), 1);
        QCOMPARE(dropped.count(), 1);
        QCOMPARE(dropped.at(0).at(0).toInt(), 1);
        QVERIFY2(contains(session.lastDropReason(), "live 2 (frame 1), no 6x4 board found in either image"),
                 session.lastDropReason().c_str());

        QVERIFY(session.collect(bumblebee("01", 2))); // the board where the kept pair has it
        QVERIFY(settle());
        QCOMPARE(session.pairCount(), 1);
        QCOMPARE(session.droppedCount(), 2);
        QCOMPARE(session.lastDropReason(), std::string("live 3 (frame 2), the board stands where a kept pair has it"));

        QVERIFY(session.collect(bumblebee("02", 3))); // a new view
        QVERIFY(settle());
        QCOMPARE(session.pairCount(), 2);
        QCOMPARE(session.acceptedCount(), 2);
        QCOMPARE(session.sameViewAs(0), -1);

        // The operator's own pairs are kept as they come, a view the session has included.
        session.addLiveFrame(bumblebee("01", 9));
        QVERIFY(settle());
        QCOMPARE(session.pairCount(), 3);
        QCOMPARE(session.pair(2).name, std::string("live 5 (frame 9)"));
        QVERIFY(!session.pair(2).automatic);
        QCOMPARE(session.sameViewAs(2), 0);
        QCOMPARE(session.droppedCount(), 2);
        session.addLiveFrame(bumblebee("03"));
        QCOMPARE(session.pair(3).name, std::string("live 6"));

        session.clear();
        QCOMPARE(session.pairCount(), 0);
        QCOMPARE(session.droppedCount(), 0);
        QVERIFY(!session.isBusy());
        session.addLiveFrame(bumblebee("01"));
        QCOMPARE(session.pair(0).name, std::string("live 1"));
        QVERIFY(voided.count() > 0);
    }

    void coverageFigures()
    {
        // Two boards of 50x50 px on a 100x100 image, overlapping by 25x50 px: 0.25 + 0.25 - 0.125.
        const ImageSize size{100, 100};
        std::vector<PairOutcome> pairs = {squareBoard(0, 0, 49, size), squareBoard(25, 0, 49, size)};
        pairs[1].rightCorners = squareBoard(50, 50, 49, size).rightCorners;
        PairOutcome rejected = squareBoard(0, 50, 49, size);
        rejected.used = false;
        pairs.push_back(rejected);
        PairOutcome otherSize = squareBoard(0, 50, 49, ImageSize{200, 100});
        pairs.push_back(otherSize);
        const BoardCoverage c = boardCoverage(pairs, cv::Size(2, 2));
        QVERIFY(c.imageSize == size);
        QCOMPARE(c.boards.size(), std::size_t(4)); // left and right of the two used pairs of that size
        QCOMPARE(c.leftShare, 0.375);
        QCOMPARE(c.rightShare, 0.5);
        QVERIFY(c.boards[0].left && !c.boards[1].left);
        QCOMPARE(c.boards[0].outline[2], cv::Point2f(49, 49));
        // Corners of another board size are left out; without a used pair there is nothing.
        QVERIFY(boardCoverage(pairs, cv::Size(3, 2)).boards.empty());
        QCOMPARE(boardCoverage({}, cv::Size(2, 2)).imageSize.width, 0);
        QCOMPARE(boardCoverage(std::vector<PairOutcome>{rejected}, cv::Size(2, 2)).leftShare, 0.0);

        // The Bumblebee2 set: three views cover less of the image than all eleven.
        CalibrationSession session;
        session.setBoard(kBumblebeeBoard);
        QCOMPARE(session.coverage().boards.size(), std::size_t(0));
        for (const char *n : {"01", "02", "03"})
            session.addLiveFrame(bumblebee(n));
        session.addLiveFrame(scene()); // rejected: not drawn
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        const BoardCoverage three = session.coverage();
        QVERIFY(three.imageSize == (ImageSize{640, 480}));
        QCOMPARE(three.boards.size(), std::size_t(6));
        const std::vector<cv::Point2f> &first = session.pair(0).outcome->leftCorners;
        QCOMPARE(three.boards[0].outline[0], first[0]);
        QCOMPARE(three.boards[0].outline[1], first[5]);
        QCOMPARE(three.boards[0].outline[2], first[23]);
        QCOMPARE(three.boards[0].outline[3], first[18]);
        QVERIFY(three.leftShare > 0.0 && three.rightShare > 0.0);

        session.clear();
        QCOMPARE(addFolderPairs(session, kBumblebee).value_or(0), 11);
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        const BoardCoverage all = session.coverage();
        qInfo("3 pairs cover %.1f %% / %.1f %%, 11 pairs %.1f %% / %.1f %% (left / right)", 100 * three.leftShare,
              100 * three.rightShare, 100 * all.leftShare, 100 * all.rightShare);
        QCOMPARE(all.boards.size(), std::size_t(22));
        QVERIFY(all.leftShare > three.leftShare && all.rightShare > three.rightShare);
        QVERIFY(all.leftShare < 1.0 && all.rightShare < 1.0);
    }

    void calibrationJob()
    {
        CalibrationSession session;
        QVERIFY(!session.calibrate()); // no pairs
        session.setBoard(kBumblebeeBoard);
        QCOMPARE(addFolderPairs(session, kBumblebee).value_or(0), 11);
        QVERIFY(!session.calibrate()); // still detecting
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        // The picture of the result is made on the worker, from the first pair used.
        std::thread::id previewThread;
        const uchar *previewFrom = nullptr;
        double previewBaseline = 0.0;
        session.setPreview([&](const StereoCalibration &c, const cv::Mat &left, const cv::Mat &right) {
            previewThread = std::this_thread::get_id();
            previewFrom = left.data;
            previewBaseline = c.baseline();
            return cv::Mat(left.rows, left.cols + right.cols, CV_8UC3, cv::Scalar::all(0));
        });
        QSignalSpy finished(&session, &CalibrationSession::calibrationFinished);
        QVERIFY(session.calibrate());
        QVERIFY(session.isCalibrating() && session.isBusy());
        QVERIFY(!session.calibrate());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QVERIFY(!session.isBusy());
        QVERIFY(session.calibrationError().empty());
        QVERIFY(session.outcome().has_value());
        const CalibrationOutcome &o = *session.outcome();
        QCOMPARE(o.usedPairs, 11);
        QVERIFY2(std::abs(o.baselineMetres - 0.120) / 0.120 < kBaselineTolerance, qPrintable(QString::number(o.baselineMetres)));
        QVERIFY(o.rmsStereo < 0.5);
        QVERIFY(o.meanAbsDyAfter < o.meanAbsDyBefore);
        QVERIFY(previewThread != std::thread::id() && previewThread != std::this_thread::get_id());
        QCOMPARE(previewFrom, session.pair(0).left.data);
        QCOMPARE(previewBaseline, o.calibration.baseline());
        QCOMPARE(session.preview().size(), cv::Size(1280, 480));
        // The pairs' verdicts are now the calibration's, with each pair's reprojection error.
        for (int i = 0; i < session.pairCount(); ++i)
            QVERIFY2(std::isfinite(session.pair(i).outcome->rmsLeft), session.pair(i).name.c_str());

        // A dropped collected frame leaves the calibration standing; a kept one voids it.
        QVERIFY(session.collect(bumblebee("05", 100)));
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        QCOMPARE(session.droppedCount(), 1);
        QVERIFY(session.outcome().has_value());
        session.setBoard({kBumblebeeBoard.innerCorners, 0.031}); // another square size voids it
        QVERIFY(!session.outcome().has_value());
        QVERIFY(session.preview().empty());
        QCOMPARE(session.pairCount(), 11);
        QVERIFY(!session.isBusy()); // the corners stand: nothing to detect again

        // A result for pairs or a board that changed meanwhile is dropped: the square size goes
        // back to 30 mm while the 31 mm job runs, and only the next job's result comes.
        QVERIFY(session.calibrate());
        session.setBoard(kBumblebeeBoard);
        QVERIFY(!session.isCalibrating());
        QVERIFY(session.calibrate());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 2, kTimeoutMs);
        QTest::qWait(200);
        QCOMPARE(finished.count(), 2);
        QVERIFY(std::abs(session.outcome()->baselineMetres - o.baselineMetres) < 1e-9);
    }

    void calibrationJobErrors()
    {
        // Two pairs with a board, one without: the job names the usable count and the rejected pair.
        CalibrationSession session;
        session.setBoard(kBumblebeeBoard);
        QSignalSpy finished(&session, &CalibrationSession::calibrationFinished);
        session.addLiveFrame(bumblebee("01"));
        session.addLiveFrame(bumblebee("02"));
        session.addLiveFrame(scene());
        QTRY_VERIFY_WITH_TIMEOUT(!session.isBusy(), kTimeoutMs);
        QVERIFY(session.calibrate());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QCOMPARE(finished.at(0).at(0).toBool(), false);
        QVERIFY(!session.outcome());
        const std::string &error = session.calibrationError();
        QVERIFY2(contains(error, "only 2 of 3 pairs are usable"), error.c_str());
        QVERIFY2(contains(error, "live 3: no 6x4 board found"), error.c_str());

        // A board size found nowhere: the job suggests the one that is.
        CalibrationSession wrongSize;
        wrongSize.setBoard({cv::Size(7, 5), 0.03});
        QSignalSpy wrongFinished(&wrongSize, &CalibrationSession::calibrationFinished);
        QCOMPARE(addFolderPairs(wrongSize, kBumblebee).value_or(0), 11);
        QTRY_VERIFY_WITH_TIMEOUT(!wrongSize.isBusy(), kTimeoutMs);
        QCOMPARE(wrongSize.acceptedCount(), 0);
        QVERIFY(wrongSize.calibrate());
        QTRY_VERIFY_WITH_TIMEOUT(wrongFinished.count() == 1, kTimeoutMs);
        const std::string &advice = wrongSize.calibrationError();
        qInfo("%s", advice.c_str());
        QVERIFY2(contains(advice, "no chessboard of 7x5 inner corners was found in any of the 11 pairs"), advice.c_str());
        QVERIFY2(contains(advice, "6x4"), advice.c_str());
        // Other inner corners detect every pair again.
        wrongSize.setBoard(kBumblebeeBoard);
        QCOMPARE(wrongSize.pendingDetections(), 11);
        QTRY_VERIFY_WITH_TIMEOUT(!wrongSize.isBusy(), kTimeoutMs);
        QCOMPARE(wrongSize.acceptedCount(), 11);
    }

    void destroyedWhileBusy()
    {
        auto session = std::make_unique<CalibrationSession>();
        session->setBoard(kBumblebeeBoard);
        QCOMPARE(addFolderPairs(*session, kBumblebee).value_or(0), 11);
        QVERIFY(session->isBusy());
        session.reset(); // no crash, no hang
        QCoreApplication::processEvents(); // results posted before the end are dropped
    }
};

QTEST_GUILESS_MAIN(TestCalibrationSession)
#include "tst_calibrationsession.moc"
