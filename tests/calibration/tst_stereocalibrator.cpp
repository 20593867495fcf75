// Chessboard stereo calibration on real pairs (a Bumblebee2 and OpenCV's sample set), scored
// against the calibrations published beside them; the symmetric-board order, and the errors.
#include "core/calibration/CalibrationReader.h"
#include "core/calibration/StereoCalibrator.h"
#include "core/io/CalibrationFolder.h"
#include "core/io/StereoPairListing.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

using namespace stereoavoid;

namespace {

const QString kBumblebee = STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard";
const QString kOpenCv = STEREOAVOID_TESTS_DATA "/opencv-chessboard";

// Tolerances against the third-party calibrations.
constexpr double kFocalTolerance = 0.02;     // Bumblebee2 against BoofCV, relative
constexpr double kOpenCvFocalTolerance = 0.04; // OpenCV's set against a run with other flags
constexpr double kBaselineTolerance = 0.02;  // relative
constexpr double kMaxStereoRms = 0.5;        // px
constexpr double kMaxDyAfter = 0.2;          // px

const ChessboardSpec kBumblebeeBoard{cv::Size(6, 4), 0.030};
const ChessboardSpec kOpenCvBoard{cv::Size(9, 6), 0.025};

double relative(double value, double reference)
{
    return std::abs(value - reference) / std::abs(reference);
}

void report(const char *what, const CalibrationOutcome &o)
{
    qInfo("%s: %d of %d pairs used (%s); fx %.2f/%.2f fy %.2f/%.2f px; baseline %.5f m; RMS left %.3f right %.3f "
          "stereo %.3f px; mean |dy| %.3f px raw, %.3f px rectified",
          what, o.usedPairs, int(o.pairs.size()), o.stereoMode.c_str(), o.calibration.K1(0, 0), o.calibration.K2(0, 0),
          o.calibration.K1(1, 1), o.calibration.K2(1, 1), o.baselineMetres, o.rmsLeft, o.rmsRight, o.rmsStereo,
          o.meanAbsDyBefore, o.meanAbsDyAfter);
    for (const PairOutcome &p : o.pairs) {
        if (p.used)
            qInfo("  %s: used%s, RMS %.3f / %.3f px", p.name.c_str(), p.reordered ? " (right corners reversed)" : "",
                  p.rmsLeft, p.rmsRight);
        else
            qInfo("  %s: rejected, %s", p.name.c_str(), p.rejectedBecause.c_str());
    }
}

bool copyPair(const QString &from, const QString &to, const QString &number)
{
    return QFile::copy(from + "/left" + number + ".jpg", to + "/left" + number + ".jpg")
        && QFile::copy(from + "/right" + number + ".jpg", to + "/right" + number + ".jpg");
}

} // namespace

class TestStereoCalibrator : public QObject
{
    Q_OBJECT

private slots:
    void bumblebee2AgainstBoofCv()
    {
        const auto o = calibrateFolder(kBumblebee.toStdString(), kBumblebeeBoard);
        QVERIFY2(o, o ? "" : o.error().c_str());
        report("Bumblebee2", *o);
        const auto boof = readCalibration((kBumblebee + "/stereo.yaml").toStdString());
        QVERIFY2(boof, boof ? "" : boof.error().c_str());

        QCOMPARE(o->pairs.size(), std::size_t(11));
        QVERIFY2(o->usedPairs >= 8, qPrintable(QString::number(o->usedPairs)));
        QVERIFY(o->imageSize == (ImageSize{640, 480}));
        const StereoCalibration &c = o->calibration;
        QVERIFY2(relative(c.K1(0, 0), boof->K1(0, 0)) < kFocalTolerance, qPrintable(QString::number(c.K1(0, 0))));
        QVERIFY2(relative(c.K1(1, 1), boof->K1(1, 1)) < kFocalTolerance, qPrintable(QString::number(c.K1(1, 1))));
        QVERIFY2(relative(c.K2(0, 0), boof->K2(0, 0)) < kFocalTolerance, qPrintable(QString::number(c.K2(0, 0))));
        QVERIFY2(relative(c.K2(1, 1), boof->K2(1, 1)) < kFocalTolerance, qPrintable(QString::number(c.K2(1, 1))));
        QVERIFY2(relative(o->baselineMetres, 0.120) < kBaselineTolerance, qPrintable(QString::number(o->baselineMetres)));
        QVERIFY2(relative(o->baselineMetres, boof->T.norm()) < kBaselineTolerance, "against BoofCV's translation");
        // The right camera is to the right: X_right = R X_left + T has T pointing to -x.
        QVERIFY(c.T.x() < 0.0);
        QVERIFY2(o->rmsStereo < kMaxStereoRms, qPrintable(QString::number(o->rmsStereo)));
        QVERIFY2(o->meanAbsDyAfter < kMaxDyAfter, qPrintable(QString::number(o->meanAbsDyAfter)));
        QVERIFY(o->meanAbsDyAfter < o->meanAbsDyBefore);
        QCOMPARE(o->baselineMetres, c.baseline()); // rectified: the same length from P2
        for (const PairOutcome &p : o->pairs) {
            if (p.used) {
                QVERIFY(std::isfinite(p.rmsLeft) && std::isfinite(p.rmsRight));
                QVERIFY2(p.rmsLeft < 1.0 && p.rmsRight < 1.0, p.name.c_str());
            }
        }
    }

    void opencvSampleAgainstStereoCalibRun()
    {
        const auto o = calibrateFolder(kOpenCv.toStdString(), kOpenCvBoard);
        QVERIFY2(o, o ? "" : o.error().c_str());
        report("OpenCV pairs", *o);
        const auto run = readCalibration((kOpenCv + "/calibration_run_dparksports/intrinsics.yml").toStdString());
        QVERIFY2(run, run ? "" : run.error().c_str());

        QCOMPARE(o->pairs.size(), std::size_t(13));
        QVERIFY2(o->usedPairs >= 10, qPrintable(QString::number(o->usedPairs)));
        const StereoCalibration &c = o->calibration;
        QVERIFY2(relative(c.K1(0, 0), run->K1(0, 0)) < kOpenCvFocalTolerance, qPrintable(QString::number(c.K1(0, 0))));
        QVERIFY2(relative(c.K1(1, 1), run->K1(1, 1)) < kOpenCvFocalTolerance, qPrintable(QString::number(c.K1(1, 1))));
        QVERIFY2(relative(c.K2(0, 0), run->K2(0, 0)) < kOpenCvFocalTolerance, qPrintable(QString::number(c.K2(0, 0))));
        QVERIFY2(relative(c.K2(1, 1), run->K2(1, 1)) < kOpenCvFocalTolerance, qPrintable(QString::number(c.K2(1, 1))));
        // That run's T is in square units.
        const double runBaseline = run->T.norm() * kOpenCvBoard.squareMetres;
        QVERIFY2(relative(o->baselineMetres, runBaseline) < kBaselineTolerance,
                 qPrintable(QStringLiteral("%1 m against %2 m").arg(o->baselineMetres).arg(runBaseline)));
        QVERIFY2(o->rmsStereo < kMaxStereoRms, qPrintable(QString::number(o->rmsStereo)));
        QVERIFY2(o->meanAbsDyAfter < kMaxDyAfter, qPrintable(QString::number(o->meanAbsDyAfter)));
        QVERIFY(o->meanAbsDyAfter < o->meanAbsDyBefore);
    }

    // A 6x4 board looks the same turned by half a turn: OpenCV finds it in either corner order.
    void symmetricBoardOrderIsMatched()
    {
        const auto files = listStereoPairs(kBumblebee.toStdString());
        QVERIFY2(files, files ? "" : files.error().c_str());
        int reordered = 0;
        std::vector<PairOutcome> detected;
        for (const StereoPairFiles &f : *files) {
            const cv::Mat left = cv::imread(f.left), right = cv::imread(f.right);
            QVERIFY(!left.empty() && !right.empty());
            PairOutcome p = detectChessboardPair(left, right, kBumblebeeBoard.innerCorners, f.name);
            QVERIFY2(p.used, (f.name + ": " + p.rejectedBecause).c_str());
            reordered += p.reordered ? 1 : 0;
            // After matching, every corner is one physical corner: the same row (the raw Bumblebee2
            // rows differ by a few pixels), a positive disparity.
            for (std::size_t k = 0; k < p.leftCorners.size(); ++k) {
                QVERIFY2(std::abs(p.leftCorners[k].y - p.rightCorners[k].y) < 12.0f, f.name.c_str());
                QVERIFY2(p.leftCorners[k].x - p.rightCorners[k].x > 0.0f, f.name.c_str());
            }
            detected.push_back(std::move(p));
        }
        qInfo("%d of %d Bumblebee2 pairs came in opposite corner orders", reordered, int(detected.size()));
        QVERIFY(reordered >= 1); // pair 11

        // Pairs handed over in the wrong order (reversed on purpose) are matched again, never used
        // as they are: the calibration comes out the same.
        const auto reference = calibrateDetectedPairs(detected, kBumblebeeBoard);
        QVERIFY2(reference, reference ? "" : reference.error().c_str());
        std::vector<PairOutcome> scrambled = detected;
        for (std::size_t i = 0; i < scrambled.size(); i += 2) {
            std::reverse(scrambled[i].rightCorners.begin(), scrambled[i].rightCorners.end());
            scrambled[i].reordered = false;
        }
        const auto again = calibrateDetectedPairs(scrambled, kBumblebeeBoard);
        QVERIFY2(again, again ? "" : again.error().c_str());
        QCOMPARE(again->usedPairs, reference->usedPairs);
        QVERIFY(again->pairs[0].reordered);
        QVERIFY(std::abs(again->baselineMetres - reference->baselineMetres) < 1e-9);
        QVERIFY(std::abs(again->rmsStereo - reference->rmsStereo) < 1e-9);

        // Corners that do not correspond in any order (left and right from different views) are
        // rejected with the reason.
        std::vector<PairOutcome> mixed = detected;
        mixed[0].rightCorners = detected[5].rightCorners;
        const auto withMixed = calibrateDetectedPairs(mixed, kBumblebeeBoard);
        QVERIFY2(withMixed, withMixed ? "" : withMixed.error().c_str());
        QVERIFY(!withMixed->pairs[0].used);
        QVERIFY2(QString::fromStdString(withMixed->pairs[0].rejectedBecause).contains(QLatin1String("corner order")),
                 withMixed->pairs[0].rejectedBecause.c_str());
        QCOMPARE(withMixed->usedPairs, reference->usedPairs - 1);
    }

    void swappedCamerasAreRejected()
    {
        const cv::Mat left = cv::imread((kOpenCv + "/left01.jpg").toStdString());
        const cv::Mat right = cv::imread((kOpenCv + "/right01.jpg").toStdString());
        const PairOutcome p = detectChessboardPair(right, left, kOpenCvBoard.innerCorners, "01 swapped");
        QVERIFY(!p.used);
        QVERIFY2(QString::fromStdString(p.rejectedBecause).contains(QLatin1String("swapped")), p.rejectedBecause.c_str());
    }

    void tooFewUsablePairs()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QVERIFY(copyPair(kBumblebee, dir.path(), "01"));
        QVERIFY(copyPair(kBumblebee, dir.path(), "02"));
        const auto two = calibrateFolder(dir.path().toStdString(), kBumblebeeBoard);
        QVERIFY(!two);
        QString message = QString::fromStdString(two.error());
        qInfo("%s", qPrintable(message));
        QVERIFY2(message.contains(QLatin1String("only 2 of 2 pairs are usable")) && message.contains(QLatin1String("at least 3")),
                 qPrintable(message));
        QVERIFY2(message.startsWith(dir.path()), qPrintable(message));

        // A third pair whose right image shows no board: named, with the reason.
        QVERIFY(QFile::copy(kBumblebee + "/left03.jpg", dir.filePath("left03.jpg")));
        QVERIFY(QFile::copy(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_right.jpg", dir.filePath("right03.jpg")));
        const auto three = calibrateFolder(dir.path().toStdString(), kBumblebeeBoard);
        QVERIFY(!three);
        message = QString::fromStdString(three.error());
        qInfo("%s", qPrintable(message));
        QVERIFY2(message.contains(QLatin1String("only 2 of 3 pairs")), qPrintable(message));
        QVERIFY2(message.contains(QLatin1String("03: board found in the left image only")), qPrintable(message));
    }

    void boardSizeThatMatchesNothing_data()
    {
        QTest::addColumn<QString>("folder");
        QTest::addColumn<QSize>("board");
        QTest::addColumn<QString>("advice");
        QTest::newRow("7x7 on the Bumblebee2 6x4 board: no advice")
            << kBumblebee << QSize(7, 7) << QString();
        QTest::newRow("7x5 squares counted on the Bumblebee2 6x4 board")
            << kBumblebee << QSize(7, 5) << QStringLiteral("try --board 6x4");
        QTest::newRow("10x7 squares counted on OpenCV's 9x6 board")
            << kOpenCv << QSize(10, 7) << QStringLiteral("try --board 9x6");
    }

    void boardSizeThatMatchesNothing()
    {
        QFETCH(QString, folder);
        QFETCH(QSize, board);
        QFETCH(QString, advice);
        const ChessboardSpec spec{cv::Size(board.width(), board.height()), 0.03};
        const auto o = calibrateFolder(folder.toStdString(), spec);
        QVERIFY(!o);
        const QString message = QString::fromStdString(o.error());
        qInfo("%s", qPrintable(message));
        const QString size = QStringLiteral("%1x%2").arg(board.width()).arg(board.height());
        QVERIFY2(message.contains(QStringLiteral("no chessboard of %1 inner corners was found in any of").arg(size)),
                 qPrintable(message));
        if (advice.isEmpty())
            QVERIFY2(!message.contains(QLatin1String("try --board")), qPrintable(message));
        else
            QVERIFY2(message.contains(advice), qPrintable(message));
    }

    void swappedBoardSize()
    {
        // ROWSxCOLS instead of COLSxROWS: either OpenCV finds the board that way too (and the
        // calibration is as good), or the message suggests the swap.
        const auto o = calibrateFolder(kOpenCv.toStdString(), ChessboardSpec{cv::Size(6, 9), 0.025});
        if (o) {
            report("6x9 on the 9x6 board", *o);
            QVERIFY(std::abs(o->baselineMetres - 0.0832) < 0.001);
            QVERIFY(o->rmsStereo < kMaxStereoRms);
        } else {
            qInfo("%s", o.error().c_str());
            QVERIFY2(QString::fromStdString(o.error()).contains(QLatin1String("try --board 9x6")), o.error().c_str());
        }
    }

    void badInput()
    {
        const auto missing = calibrateFolder("/nonexistent/folder", kBumblebeeBoard);
        QVERIFY(!missing);
        QVERIFY2(QString::fromStdString(missing.error()).contains(QLatin1String("/nonexistent/folder")),
                 missing.error().c_str());
        QTemporaryDir empty;
        const auto none = calibrateFolder(empty.path().toStdString(), kBumblebeeBoard);
        QVERIFY(!none);
        QVERIFY2(QString::fromStdString(none.error()).contains(QLatin1String("no stereo pairs")), none.error().c_str());
        const auto noSquare = calibrateFolder(kBumblebee.toStdString(), ChessboardSpec{cv::Size(6, 4), 0.0});
        QVERIFY(!noSquare);
        QVERIFY2(QString::fromStdString(noSquare.error()).contains(QLatin1String("square size")), noSquare.error().c_str());
    }
};

QTEST_APPLESS_MAIN(TestStereoCalibrator)
#include "tst_stereocalibrator.moc"
