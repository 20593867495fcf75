// The calibration dialog offscreen: the Bumblebee2 chessboard folder through the chooser seam,
// the pairs listed and judged, a calibration off the GUI thread, its figures and preview, saving
// and reading back; live pairs, one at a time and collected automatically; the errors; closing
// while busy.
#include "core/calibration/CalibrationReader.h"
#include "ui/CalibrationWizard.h"

#include <QCheckBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

using namespace stereoavoid;

namespace {

const QString kBumblebee = STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard";
const ChessboardSpec kBumblebeeBoard{cv::Size(6, 4), 0.030};
constexpr int kTimeoutMs = 60000;

cv::Mat readImage(const char *name)
{
    return cv::imread((kBumblebee + "/" + name + ".jpg").toStdString());
}

template <typename T>
T *child(const QObject &parent, const char *name)
{
    return parent.findChild<T *>(QString::fromLatin1(name));
}

} // namespace

class TestCalibrationWizard : public QObject
{
    Q_OBJECT

private slots:
    void defaults()
    {
        CalibrationWizard wizard;
        QVERIFY(!wizard.isModal());
        const ChessboardSpec board = wizard.board();
        QCOMPARE(board.innerCorners, cv::Size(9, 6));
        QCOMPARE(board.squareMetres, 0.025);
        QVERIFY(!child<QPushButton>(wizard, "calibrate")->isEnabled());
        QVERIFY(!child<QPushButton>(wizard, "save")->isEnabled());
    }

    void folderCalibrateSave()
    {
        CalibrationWizard wizard;
        int folderAsked = 0;
        QTemporaryDir out;
        QVERIFY(out.isValid());
        const QString savePath = out.filePath(QStringLiteral("bumblebee2.yaml"));
        wizard.setChoosers({[&](QWidget *) {
                                ++folderAsked;
                                return kBumblebee;
                            },
                            [&](QWidget *) { return savePath; }});
        wizard.setBoard(kBumblebeeBoard);
        wizard.show();
        QVERIFY(QTest::qWaitForWindowExposed(&wizard));
        QSignalSpy ready(&wizard, &CalibrationWizard::calibrationReady);
        QSignalSpy finished(&wizard, &CalibrationWizard::calibrationFinished);

        child<QPushButton>(wizard, "chooseFolder")->click();
        QCOMPARE(folderAsked, 1);
        QCOMPARE(wizard.pairCount(), 11);
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);

        // Every pair listed, with its verdict and its corners drawn on a thumbnail.
        auto *list = child<QListWidget>(wizard, "pairList");
        QCOMPARE(list->count(), 11);
        QCOMPARE(wizard.acceptedCount(), 11);
        for (int i = 0; i < list->count(); ++i) {
            const QListWidgetItem *item = list->item(i);
            QVERIFY2(item->text().contains(QLatin1String("accepted")), qPrintable(item->text()));
            QVERIFY(item->data(Qt::UserRole).toBool());
            QVERIFY(!item->icon().isNull());
        }
        // Pair 11 shows the board in opposite corner orders: reversed, and said so.
        QVERIFY2(list->item(10)->text().contains(QLatin1String("reversed")), qPrintable(list->item(10)->text()));
        auto *coverage = child<QLabel>(wizard, "coverageView");
        QVERIFY(!coverage->pixmap().isNull());
        QCOMPARE(coverage->pixmap().width(), 320);

        // Calibrate in the background: the GUI thread keeps running meanwhile.
        auto *calibrate = child<QPushButton>(wizard, "calibrate");
        QVERIFY(calibrate->isEnabled());
        calibrate->click();
        QVERIFY(wizard.isBusy());
        QVERIFY(!calibrate->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QVERIFY2(wizard.lastError().isEmpty(), qPrintable(wizard.lastError()));
        QVERIFY(wizard.outcome().has_value());
        const CalibrationOutcome &o = *wizard.outcome();
        QVERIFY(std::abs(o.baselineMetres - 0.120) < 0.0024);
        QVERIFY(o.rmsStereo < 0.5);
        QVERIFY(o.meanAbsDyAfter < 0.2);

        // The figures are shown: RMS per camera and stereo, baseline, |dy| before and after.
        const QString figures = child<QLabel>(wizard, "figures")->text();
        qInfo("%s", qPrintable(figures));
        QVERIFY2(figures.contains(QStringLiteral("stereo %1 px").arg(o.rmsStereo, 0, 'f', 3)), qPrintable(figures));
        QVERIFY2(figures.contains(QStringLiteral("left %1 px").arg(o.rmsLeft, 0, 'f', 3)), qPrintable(figures));
        QVERIFY2(figures.contains(QStringLiteral("Baseline: %1 m").arg(o.baselineMetres, 0, 'f', 4)), qPrintable(figures));
        QVERIFY2(figures.contains(QStringLiteral("%1 px rectified").arg(o.meanAbsDyAfter, 0, 'f', 3)), qPrintable(figures));
        QVERIFY2(list->item(0)->text().contains(QLatin1String("RMS")), qPrintable(list->item(0)->text()));

        // A rectified pair, side by side, with rows drawn across.
        const QPixmap preview = child<QLabel>(wizard, "rectifiedPreview")->pixmap();
        QVERIFY(!preview.isNull());
        QCOMPARE(preview.width(), 640);
        QCOMPARE(preview.height(), 240);

        QCOMPARE(ready.count(), 1);
        QVERIFY(ready.at(0).at(1).toString().isEmpty());

        // Save... writes the YAML that readCalibration reads back, and hands it over again.
        auto *save = child<QPushButton>(wizard, "save");
        QVERIFY(save->isEnabled());
        save->click();
        QCOMPARE(ready.count(), 2);
        QCOMPARE(ready.at(1).at(1).toString(), savePath);
        const auto back = readCalibration(savePath.toStdString());
        QVERIFY2(back, back ? "" : back.error().c_str());
        QVERIFY(back->imageSize == (ImageSize{640, 480}));
        QVERIFY((back->K1 - o.calibration.K1).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((back->T - o.calibration.T).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY(std::abs(back->baseline() - o.baselineMetres) < 1e-6);
        const auto handed = qvariant_cast<StereoCalibration>(ready.at(1).at(0));
        QVERIFY((handed.P2 - o.calibration.P2).cwiseAbs().maxCoeff() < 1e-12);
    }

    void livePairsAndTooFew()
    {
        CalibrationWizard wizard;
        wizard.setBoard(kBumblebeeBoard);
        QSignalSpy finished(&wizard, &CalibrationWizard::calibrationFinished);
        QSignalSpy ready(&wizard, &CalibrationWizard::calibrationReady);
        for (const char *n : {"01", "02"}) {
            const cv::Mat left = cv::imread((kBumblebee + "/left" + n + ".jpg").toStdString());
            const cv::Mat right = cv::imread((kBumblebee + "/right" + n + ".jpg").toStdString());
            QVERIFY(!left.empty() && !right.empty());
            wizard.addPair(left, right);
        }
        // A frame without the board (the sample scene).
        const cv::Mat scene = cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_left.jpg");
        wizard.addPair(scene, cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_right.jpg"));
        QCOMPARE(wizard.pairCount(), 3);
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        QCOMPARE(wizard.acceptedCount(), 2);
        auto *list = child<QListWidget>(wizard, "pairList");
        QVERIFY2(list->item(2)->text().contains(QLatin1String("rejected, no 6x4 board found in either image")),
                 qPrintable(list->item(2)->text()));
        QVERIFY(!list->item(2)->data(Qt::UserRole).toBool());

        child<QPushButton>(wizard, "calibrate")->click();
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QCOMPARE(finished.at(0).at(0).toBool(), false);
        QCOMPARE(ready.count(), 0);
        const QString status = child<QLabel>(wizard, "status")->text();
        QVERIFY2(status.contains(QLatin1String("only 2 of 3 pairs are usable")), qPrintable(status));
        QVERIFY2(status.contains(QLatin1String("live 3: no 6x4 board found")), qPrintable(status));
        QVERIFY(!child<QPushButton>(wizard, "save")->isEnabled());
        QVERIFY(!wizard.saveTo(QStringLiteral("/tmp/never-written.yaml")));
    }

    void liveSourceOneAtATime()
    {
        CalibrationWizard wizard;
        wizard.setBoard(kBumblebeeBoard);
        auto *addLive = child<QPushButton>(wizard, "addLivePair");
        auto *autoCollect = child<QCheckBox>(wizard, "autoCollect");
        // Without a live source the buttons are off and asking gives a reason.
        QVERIFY(!addLive->isEnabled());
        QVERIFY(!autoCollect->isEnabled());
        QVERIFY(!wizard.addLivePair());
        QCOMPARE(wizard.lastError(), QStringLiteral("no live source"));

        std::optional<CalibrationWizard::LiveFrame> newest;
        wizard.setLiveSource([&] { return newest; });
        QVERIFY(addLive->isEnabled());
        QVERIFY(!wizard.addLivePair()); // the source has nothing yet
        QVERIFY2(wizard.lastError().contains(QLatin1String("not delivered a frame")), qPrintable(wizard.lastError()));
        QCOMPARE(wizard.pairCount(), 0);

        newest = CalibrationWizard::LiveFrame{readImage("left01"), readImage("right01"), 41};
        addLive->click();
        QCOMPARE(wizard.pairCount(), 1);
        QVERIFY(wizard.lastError().isEmpty());
        // A copy was taken: the source may reuse its buffers.
        newest->left.setTo(cv::Scalar::all(0));
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        QCOMPARE(wizard.acceptedCount(), 1);
        const QString text = child<QListWidget>(wizard, "pairList")->item(0)->text();
        QVERIFY2(text.startsWith(QLatin1String("live 1 (frame 41): accepted")), qPrintable(text));
    }

    void autoCollectKeepsNewViewsOnly()
    {
        CalibrationWizard wizard;
        wizard.setBoard(kBumblebeeBoard);
        wizard.setAutoCollectInterval(std::chrono::milliseconds(5));
        // What the camera shows in turn: a board, the same frame again, a scene without a board,
        // the board where it was, then two new views; the last frame stays (the source paused).
        const std::vector<CalibrationWizard::LiveFrame> stream = {
            {readImage("left01"), readImage("right01"), 0},
            {readImage("left01"), readImage("right01"), 0},
            {cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_left.jpg"),
             cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_right.jpg"), 1},
            {readImage("left01"), readImage("right01"), 2},
            {readImage("left02"), readImage("right02"), 3},
            {readImage("left03"), readImage("right03"), 4},
        };
        std::size_t asked = 0;
        wizard.setLiveSource([&] { return std::optional(stream[std::min(asked++, stream.size() - 1)]); });
        child<QCheckBox>(wizard, "autoCollect")->setChecked(true);
        QVERIFY(wizard.isAutoCollecting());
        QTRY_VERIFY_WITH_TIMEOUT(asked > stream.size() + 2 && !wizard.isBusy(), kTimeoutMs);

        QCOMPARE(wizard.pairCount(), 3);
        QCOMPARE(wizard.acceptedCount(), 3);
        QCOMPARE(wizard.autoSkipped(), 2);
        auto *list = child<QListWidget>(wizard, "pairList");
        QCOMPARE(list->count(), 3);
        int i = 0;
        for (const char *frame : {"(frame 0)", "(frame 3)", "(frame 4)"})
            QVERIFY2(list->item(i++)->text().contains(QLatin1String(frame)), qPrintable(list->item(i - 1)->text()));
        const QString status = child<QLabel>(wizard, "status")->text();
        QVERIFY2(status.contains(QLatin1String("2 collected frames dropped")), qPrintable(status));
        QVERIFY2(status.contains(QLatin1String("(frame 2), the board stands where a kept pair has it")), qPrintable(status));

        child<QCheckBox>(wizard, "autoCollect")->setChecked(false);
        QVERIFY(!wizard.isAutoCollecting());
        const std::size_t askedWhenStopped = asked;
        QTest::qWait(50);
        QCOMPARE(asked, askedWhenStopped);
    }

    void autoCollectStopsForTheCalibrationAndKeepsItsResult()
    {
        CalibrationWizard wizard;
        wizard.setBoard(kBumblebeeBoard);
        QVERIFY(wizard.loadFolder(kBumblebee));
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        // The camera shows a view the folder already has, or one without a board; `advance`
        // says whether its frames are new.
        long long sequence = 100;
        bool board = true;
        bool advance = true;
        wizard.setAutoCollectInterval(std::chrono::milliseconds(5));
        wizard.setLiveSource([&] {
            const long long s = advance ? sequence++ : sequence;
            if (board)
                return std::optional(CalibrationWizard::LiveFrame{readImage("left05"), readImage("right05"), s});
            return std::optional(CalibrationWizard::LiveFrame{cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/wall01_left.jpg"),
                                                              cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/wall01_right.jpg"), s});
        });
        QSignalSpy finished(&wizard, &CalibrationWizard::calibrationFinished);
        wizard.calibrate();
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QVERIFY(wizard.outcome().has_value());

        // Collected frames that are dropped leave the calibration standing.
        wizard.setAutoCollect(true);
        QTRY_VERIFY_WITH_TIMEOUT(wizard.autoSkipped() >= 2, kTimeoutMs);
        board = false;
        const int skipped = wizard.autoSkipped();
        QTRY_VERIFY_WITH_TIMEOUT(wizard.autoSkipped() >= skipped + 2, kTimeoutMs);
        wizard.setAutoCollect(false);
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        QVERIFY(wizard.outcome().has_value());
        QCOMPARE(wizard.pairCount(), 11);
        const QString calibrated = child<QLabel>(wizard, "status")->text();
        QVERIFY2(calibrated.startsWith(QLatin1String("Calibrated")), qPrintable(calibrated));

        // Calibrating again stops the collection (collecting slowly enough to find it idle).
        wizard.setAutoCollectInterval(std::chrono::milliseconds(400));
        wizard.setAutoCollect(true);
        QVERIFY(wizard.isAutoCollecting());
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        wizard.calibrate();
        QVERIFY(!wizard.isAutoCollecting());
        QVERIFY(!child<QCheckBox>(wizard, "autoCollect")->isChecked());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 2, kTimeoutMs);

        // One dropped frame is told in the singular, with its reason.
        wizard.clearPairs();
        advance = false;
        ++sequence;
        wizard.setAutoCollect(true);
        QTRY_VERIFY_WITH_TIMEOUT(wizard.autoSkipped() == 1 && !wizard.isBusy(), kTimeoutMs);
        QTest::qWait(50);
        QCOMPARE(wizard.autoSkipped(), 1); // the same frame is not taken twice
        wizard.setAutoCollect(false);
        const QString status = child<QLabel>(wizard, "status")->text();
        const QRegularExpression told(QStringLiteral("1 collected frame dropped: live \\d+ \\(frame \\d+\\), no 6x4 board"));
        QVERIFY2(status.contains(told), qPrintable(status));
    }

    void boardSizeMatchesNothing()
    {
        CalibrationWizard wizard;
        wizard.setBoard(ChessboardSpec{cv::Size(7, 5), 0.03});
        QVERIFY(wizard.loadFolder(kBumblebee));
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy(), kTimeoutMs);
        QCOMPARE(wizard.acceptedCount(), 0);
        QSignalSpy finished(&wizard, &CalibrationWizard::calibrationFinished);
        wizard.calibrate();
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kTimeoutMs);
        QVERIFY2(wizard.lastError().contains(QLatin1String("no chessboard of 7x5 inner corners")), qPrintable(wizard.lastError()));
        QVERIFY2(wizard.lastError().contains(QLatin1String("6x4")), qPrintable(wizard.lastError()));

        // Changing the board size detects the pairs again.
        child<QSpinBox>(wizard, "boardColumns")->setValue(6);
        child<QSpinBox>(wizard, "boardRows")->setValue(4);
        QTRY_VERIFY_WITH_TIMEOUT(!wizard.isBusy() && wizard.acceptedCount() == 11, kTimeoutMs);
    }

    void badFolder()
    {
        CalibrationWizard wizard;
        QTemporaryDir empty;
        QVERIFY(!wizard.loadFolder(empty.path()));
        QVERIFY2(wizard.lastError().contains(empty.path()), qPrintable(wizard.lastError()));
        QCOMPARE(wizard.pairCount(), 0);
        // A cancelled chooser does nothing.
        wizard.setChoosers({[](QWidget *) { return QString(); }, {}});
        child<QPushButton>(wizard, "chooseFolder")->click();
        QCOMPARE(wizard.pairCount(), 0);
    }

    void closesWhileBusy()
    {
        // Destroyed with detections queued and a calibration maybe running: no crash, no hang.
        auto wizard = std::make_unique<CalibrationWizard>();
        wizard->setBoard(kBumblebeeBoard);
        QVERIFY(wizard->loadFolder(kBumblebee));
        QVERIFY(wizard->isBusy());
        wizard.reset();
        QCoreApplication::processEvents(); // results posted before the end are dropped
    }
};

QTEST_MAIN(TestCalibrationWizard)
#include "tst_calibrationwizard.moc"
