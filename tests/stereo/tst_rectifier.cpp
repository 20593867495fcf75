// Rectification of real chessboard pairs with their calibrations: after it, matching corners share
// a row. Also the pass-through of rectified pairs and the size checks.
#include "core/CalibrationReader.h"
#include "core/Rectifier.h"

#include <QFile>
#include <QTest>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace stereoavoid;

namespace {

std::vector<cv::Point2f> corners(const cv::Mat &image, cv::Size pattern)
{
    cv::Mat grey;
    if (image.channels() == 3)
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else
        grey = image;
    std::vector<cv::Point2f> found;
    if (!cv::findChessboardCorners(grey, pattern, found, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return {};
    cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
    return found;
}

// A symmetric board can be found in opposite corner orders in the two images; pair the corners
// so that the first ones are the same physical corner (same row, positive disparity).
void alignOrder(const std::vector<cv::Point2f> &left, std::vector<cv::Point2f> &right)
{
    const auto cost = [&](bool reversed) {
        const cv::Point2f r = reversed ? right.back() : right.front();
        return std::abs(left.front().y - r.y) + (left.front().x - r.x < 0 ? 1000.0f : 0.0f);
    };
    if (cost(true) < cost(false))
        std::reverse(right.begin(), right.end());
}

struct RowError {
    double meanAbsDy = 0.0;
    int pairs = 0;
};

RowError rowError(const std::string &folder, int count, cv::Size pattern, Rectifier *rectifier)
{
    RowError e;
    double sum = 0.0;
    int points = 0;
    for (int i = 1; i <= count; ++i) {
        const QString n = QStringLiteral("%1").arg(i, 2, 10, QLatin1Char('0'));
        const std::string leftPath = folder + "/left" + n.toStdString() + ".jpg";
        const std::string rightPath = folder + "/right" + n.toStdString() + ".jpg";
        if (!QFile::exists(QString::fromStdString(leftPath)))
            continue; // OpenCV's set has no pair 10
        const cv::Mat rawLeft = cv::imread(leftPath);
        const cv::Mat rawRight = cv::imread(rightPath);
        if (rawLeft.empty() || rawRight.empty())
            return {};
        cv::Mat left = rawLeft, right = rawRight;
        if (rectifier && !rectifier->rectify(rawLeft, rawRight, left, right))
            return {};
        const auto l = corners(left, pattern);
        auto r = corners(right, pattern);
        if (l.empty() || r.size() != l.size())
            continue;
        alignOrder(l, r);
        for (std::size_t k = 0; k < l.size(); ++k)
            sum += std::abs(double(l[k].y) - double(r[k].y));
        points += int(l.size());
        ++e.pairs;
    }
    e.meanAbsDy = points > 0 ? sum / points : 1e9;
    return e;
}

} // namespace

class TestRectifier : public QObject
{
    Q_OBJECT

private slots:
    void chessboardRowsAgree_data()
    {
        QTest::addColumn<QString>("folder");
        QTest::addColumn<QString>("calibration");
        QTest::addColumn<int>("count");
        QTest::addColumn<QSize>("pattern");
        QTest::addColumn<int>("minimumPairs");
        QTest::newRow("Bumblebee2, BoofCV calibration, 6x4 corners")
            << QStringLiteral(STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard")
            << QStringLiteral(STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard/stereo.yaml") << 11 << QSize(6, 4) << 8;
        QTest::newRow("OpenCV's pairs, stereo_calib calibration, 9x6 corners")
            << QStringLiteral(STEREOAVOID_TESTS_DATA "/opencv-chessboard")
            << QStringLiteral(STEREOAVOID_TESTS_DATA "/opencv-chessboard/calibration_run_dparksports/intrinsics.yml") << 14
            << QSize(9, 6) << 8;
    }

    void chessboardRowsAgree()
    {
        QFETCH(QString, folder);
        QFETCH(QString, calibration);
        QFETCH(int, count);
        QFETCH(QSize, pattern);
        QFETCH(int, minimumPairs);
        const cv::Size size(pattern.width(), pattern.height());
        auto c = readCalibration(calibration.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        Rectifier rectifier;
        rectifier.setCalibration(*c);

        const RowError before = rowError(folder.toStdString(), count, size, nullptr);
        const RowError after = rowError(folder.toStdString(), count, size, &rectifier);
        qInfo("mean |y_left - y_right| of corners: %.3f px raw (%d pairs), %.3f px rectified (%d pairs)",
              before.meanAbsDy, before.pairs, after.meanAbsDy, after.pairs);
        QVERIFY2(after.pairs >= minimumPairs, qPrintable(QString::number(after.pairs)));
        QVERIFY2(after.meanAbsDy < 0.5, qPrintable(QString::number(after.meanAbsDy)));
        QVERIFY(after.meanAbsDy < before.meanAbsDy);
    }

    void withoutCalibrationPairsPassThrough()
    {
        Rectifier rectifier;
        const cv::Mat1b left(4, 6, uchar(7)), right(4, 6, uchar(9));
        cv::Mat l, r;
        QVERIFY(rectifier.rectify(left, right, l, r));
        QCOMPARE(l.data, left.data); // not even copied
        QCOMPARE(r.data, right.data);
    }

    void sizeChecks()
    {
        Rectifier rectifier;
        cv::Mat l, r;
        const auto mismatched = rectifier.rectify(cv::Mat1b(480, 640), cv::Mat1b(480, 320), l, r);
        QVERIFY(!mismatched);
        QVERIFY(QString::fromStdString(mismatched.error()).contains(QLatin1String("left is 640x480 and right is 320x480")));

        auto c = readCalibration(STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml");
        QVERIFY(c);
        rectifier.setCalibration(*c);
        const auto wrong = rectifier.rectify(cv::Mat1b(768, 1024), cv::Mat1b(768, 1024), l, r);
        QVERIFY(!wrong);
        const QString message = QString::fromStdString(wrong.error());
        QVERIFY2(message.contains(QLatin1String("640x480")) && message.contains(QLatin1String("1024x768")), qPrintable(message));
    }
};

QTEST_APPLESS_MAIN(TestRectifier)
#include "tst_rectifier.moc"
