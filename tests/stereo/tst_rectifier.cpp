// Rectification of real chessboard pairs with their calibrations: after it, matching corners share
// a row. Point Grey's B-spline warps (a Bumblebee2's factory .cal) on synthetic raw frames. Also
// the pass-through of rectified pairs and the size checks.
#include "core/calibration/CalibrationReader.h"
#include "core/stereo/Rectifier.h"
#include "core/calibration/triclops/TriclopsWarp.h"

#include <QFile>
#include <QTest>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace stereoavoid;

namespace {

const QString kTriclops = STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal";

// Soft lines one pixel wide (a Gaussian across them), every `spacing` pixels from `first`, along
// rows (horizontal lines) or columns: their centroids locate them to a small fraction of a pixel.
cv::Mat1f linePattern(cv::Size size, bool horizontal, int first, int spacing)
{
    cv::Mat1f pattern(size, 0.0f);
    for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
            const int along = horizontal ? y : x;
            const int offset = ((along - first) % spacing + spacing) % spacing;
            const int distance = std::min(offset, spacing - offset);
            pattern(y, x) = 255.0f * std::exp(-0.5f * float(distance * distance) / (1.2f * 1.2f));
        }
    }
    return pattern;
}

// What the raw camera sees of a rectified scene: each raw pixel samples the scene where the
// inverse warp puts it.
cv::Mat rawThroughInverseWarp(const TriclopsCalibration &calibration, const TriclopsCamera &camera,
                              const cv::Mat1f &rectified)
{
    const ImageSize size{rectified.cols, rectified.rows};
    auto maps = triclopsWarpMaps(calibration, camera, size, TriclopsWarpDirection::RawToRectified);
    if (!maps)
        return {};
    const cv::Mat x(rectified.size(), CV_32FC1, maps->x.data()), y(rectified.size(), CV_32FC1, maps->y.data());
    cv::Mat raw;
    cv::remap(rectified, raw, x, y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    raw.convertTo(raw, CV_8U);
    return raw;
}

// Where each line is found, every 8th column (or row) across the image: the largest and mean
// distance of its centroid from where it was drawn, leaving out a margin (a fraction of the
// image) on every side.
struct LineError {
    double max = 0.0;
    double mean = 0.0;
};

LineError lineError(const cv::Mat &image, bool horizontal, int first, int spacing, double margin = 0.0)
{
    const int across = horizontal ? image.rows : image.cols; // the coordinate the lines are at
    const int along = horizontal ? image.cols : image.rows;
    const int acrossMargin = int(margin * across), alongMargin = int(margin * along);
    LineError e;
    double sum = 0.0;
    int count = 0;
    for (int line = first; line + 6 < across - acrossMargin; line += spacing) {
        if (line - 6 < acrossMargin)
            continue;
        for (int t = std::max(4, alongMargin); t < along - std::max(4, alongMargin); t += 8) {
            double weight = 0.0, moment = 0.0;
            for (int d = -6; d <= 6; ++d) {
                const double v = horizontal ? image.at<uchar>(line + d, t) : image.at<uchar>(t, line + d);
                weight += v;
                moment += v * d;
            }
            const double error = weight > 0.0 ? std::abs(moment / weight) : 6.0; // no line: as far as seen
            e.max = std::max(e.max, error);
            sum += error;
            ++count;
        }
    }
    e.mean = count ? sum / count : 1e9;
    return e;
}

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

    // Raw frames made by looking at straight lines through the inverse warps come out of the
    // rectifier with the lines straight and where they were drawn.
    void triclopsWarpsStraightenLines_data()
    {
        QTest::addColumn<bool>("horizontal");
        QTest::newRow("horizontal lines (rows)") << true;
        QTest::newRow("vertical lines (columns)") << false;
    }

    void triclopsWarpsStraightenLines()
    {
        QFETCH(bool, horizontal);
        if (!QFile::exists(kTriclops))
            QSKIP(qPrintable(kTriclops + " is not there (shared data beside the repository)"));
        const auto triclops = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(triclops, triclops ? "" : triclops.error().c_str());
        const auto c = readCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        QVERIFY(c->warp);

        const cv::Size size(1024, 768);
        constexpr int first = 20, spacing = 40;
        const cv::Mat1f scene = linePattern(size, horizontal, first, spacing);
        const cv::Mat rawLeft = rawThroughInverseWarp(*triclops, *triclops->leftCamera(), scene);
        const cv::Mat rawRight = rawThroughInverseWarp(*triclops, *triclops->rightCamera(), scene);
        QVERIFY(!rawLeft.empty() && !rawRight.empty());

        Rectifier rectifier;
        rectifier.setCalibration(*c);
        cv::Mat left, right;
        const auto done = rectifier.rectify(rawLeft, rawRight, left, right);
        QVERIFY2(done, done ? "" : done.error().c_str());
        QCOMPARE(left.size(), size);

        // The rectified frames show the scene again; the raw ones, bent by the lens, do not.
        cv::Mat1f leftF, rightF, rawF;
        left.convertTo(leftF, CV_32F);
        right.convertTo(rightF, CV_32F);
        rawRight.convertTo(rawF, CV_32F);
        const double rawDifference = cv::norm(rawF, scene, cv::NORM_L1) / double(scene.total());
        const double leftDifference = cv::norm(leftF, scene, cv::NORM_L1) / double(scene.total());
        const double rightDifference = cv::norm(rightF, scene, cv::NORM_L1) / double(scene.total());

        const LineError rawError = lineError(rawRight, horizontal, first, spacing);
        const LineError leftError = lineError(left, horizontal, first, spacing);
        const LineError rightError = lineError(right, horizontal, first, spacing);
        const LineError leftInner = lineError(left, horizontal, first, spacing, 0.05);
        const LineError rightInner = lineError(right, horizontal, first, spacing, 0.05);
        qInfo("%s lines, mean |image - scene|: raw %.1f, rectified left %.2f, right %.2f grey levels; distance from "
              "where drawn: raw mean %.2f px; rectified left max %.3f (%.3f inside a 5 %% margin) mean %.3f px, "
              "right max %.3f (%.3f) mean %.3f px",
              horizontal ? "horizontal" : "vertical", rawDifference, leftDifference, rightDifference, rawError.mean,
              leftError.max, leftInner.max, leftError.mean, rightError.max, rightInner.max, rightError.mean);
        QVERIFY2(rawDifference > 20.0, qPrintable(QString::number(rawDifference)));
        QVERIFY2(rawError.mean > 1.0, qPrintable(QString::number(rawError.mean))); // the raw lines are elsewhere
        for (const double d : {leftDifference, rightDifference})
            QVERIFY2(d < 4.0, qPrintable(QString::number(d)));
        // The scene was warped to raw with the inverse warps, least exact at the corners (see
        // tst_triclopscalibration): that error dominates these figures, not the rectifier's.
        for (const LineError &e : {leftError, rightError}) {
            QVERIFY2(e.max < 1.0, qPrintable(QString::number(e.max)));
            QVERIFY2(e.mean < 0.1, qPrintable(QString::number(e.mean)));
        }
        for (const LineError &e : {leftInner, rightInner})
            QVERIFY2(e.max < 0.4, qPrintable(QString::number(e.max)));

        // The maps are kept for the next pair of the same size: same result.
        cv::Mat again, againRight;
        QVERIFY(rectifier.rectify(rawLeft, rawRight, again, againRight));
        QCOMPARE(cv::norm(again, left, cv::NORM_INF), 0.0);
    }

    // The BoofCV Bumblebee2 images are 640x480 frames of another camera: the 1024x768 factory
    // calibration says so instead of rectifying them.
    void triclopsCalibrationRefusesOtherFrames()
    {
        if (!QFile::exists(kTriclops))
            QSKIP(qPrintable(kTriclops + " is not there (shared data beside the repository)"));
        const auto c = readCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        cv::Mat rawLeft = cv::imread(STEREOAVOID_SHARED_DATA "/bumblebee2_boofcv/pairs_unrectified/chair01_left.jpg");
        cv::Mat rawRight = cv::imread(STEREOAVOID_SHARED_DATA "/bumblebee2_boofcv/pairs_unrectified/chair01_right.jpg");
        if (rawLeft.empty() || rawRight.empty()) {
            rawLeft = cv::Mat1b(480, 640, uchar(0));
            rawRight = rawLeft.clone();
        }
        QCOMPARE(rawLeft.size(), cv::Size(640, 480));
        Rectifier rectifier;
        rectifier.setCalibration(*c);
        cv::Mat left, right;
        const auto wrong = rectifier.rectify(rawLeft, rawRight, left, right);
        QVERIFY(!wrong);
        const QString message = QString::fromStdString(wrong.error());
        qInfo("%s", qPrintable(message));
        QVERIFY2(message.startsWith(kTriclops) && message.contains(QLatin1String("1024x768"))
                     && message.contains(QLatin1String("640x480")),
                 qPrintable(message));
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

    // --downscale: one remap straight to the processed size, which must be the full-size
    // rectification reduced (up to the block average INTER_AREA takes and a bilinear tap does not).
    void downscaleRectifiesToTheProcessedSize_data()
    {
        QTest::addColumn<int>("factor");
        QTest::addColumn<double>("largestMeanDifference"); // grey levels; measured 0.85 at 1/2, 2.8 at 1/4
        QTest::newRow("half") << 2 << 3.0;
        QTest::newRow("quarter") << 4 << 6.0;
    }

    void downscaleRectifiesToTheProcessedSize()
    {
        QFETCH(int, factor);
        QFETCH(double, largestMeanDifference);
        auto c = readCalibration(STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml");
        QVERIFY(c);
        const cv::Mat rawLeft = cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_left.jpg", cv::IMREAD_GRAYSCALE);
        const cv::Mat rawRight = cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_right.jpg", cv::IMREAD_GRAYSCALE);
        QVERIFY(!rawLeft.empty() && !rawRight.empty());

        Rectifier full, reduced;
        full.setCalibration(*c);
        reduced.setCalibration(*c);
        QVERIFY(reduced.setDownscale(factor));
        cv::Mat fl, fr, l, r;
        QVERIFY(full.rectify(rawLeft, rawRight, fl, fr));
        QVERIFY(reduced.rectify(rawLeft, rawRight, l, r));
        const cv::Size processed(640 / factor, 480 / factor);
        QCOMPARE(l.size(), processed);
        QCOMPARE(r.size(), processed);
        cv::Mat expected;
        cv::resize(fl, expected, processed, 0, 0, cv::INTER_AREA);
        // Away from the border, where the full-size image has no raw pixels to average.
        const cv::Rect inner(4, 4, processed.width - 8, processed.height - 8);
        const double difference = cv::norm(l(inner), expected(inner), cv::NORM_L1) / double(inner.area());
        qInfo("mean difference to the full-size rectification reduced: %.2f grey levels", difference);
        QVERIFY2(difference < largestMeanDifference, qPrintable(QString::number(difference)));

        // The processed calibration is the camera at that size: f and the principal point scale.
        QVERIFY(reduced.processedCalibration());
        const StereoCalibration &p = *reduced.processedCalibration();
        QCOMPARE(p.imageSize, (ImageSize{processed.width, processed.height}));
        QVERIFY(std::abs(p.focalLength() - c->focalLength() / factor) < 1e-9);
        QVERIFY(std::abs(p.principalPoint().x() - ((c->principalPoint().x() + 0.5) / factor - 0.5)) < 1e-9);
        QVERIFY(std::abs(p.baseline() - c->baseline()) < 1e-9);
        // A point keeps its place in space: (x, y, d) at full size is (x', y', d / factor) here.
        const Eigen::Vector3d there = c->reproject(300.0, 200.0, 40.0);
        const Eigen::Vector3d here =
            p.reproject((300.0 + 0.5) / factor - 0.5, (200.0 + 0.5) / factor - 0.5, 40.0 / factor);
        QVERIFY2((there - here).norm() < 1e-6 * there.norm(), qPrintable(QString::number((there - here).norm())));

        // The view is of the full image, in the raw image's colours.
        const cv::Mat colour = cv::imread(STEREOAVOID_TEST_DATA "/bumblebee2/chair01_left.jpg");
        const cv::Mat shown = reduced.viewOf(colour).image();
        QCOMPARE(shown.size(), cv::Size(640, 480));
        QCOMPARE(shown.channels(), 3);
    }

    void downscaleWithoutCalibrationReducesOnce()
    {
        Rectifier rectifier;
        QVERIFY(rectifier.setDownscale(2));
        cv::Mat1b left(480, 640), right(480, 640);
        cv::randu(left, 0, 256);
        cv::randu(right, 0, 256);
        cv::Mat l, r, expected;
        QVERIFY(rectifier.rectify(left, right, l, r));
        QCOMPARE(l.size(), cv::Size(320, 240));
        cv::resize(left, expected, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
        QCOMPARE(cv::norm(l, expected, cv::NORM_INF), 0.0);
        QVERIFY(!rectifier.processedCalibration());
    }

    void downscaleRefusesOtherFactors_data()
    {
        QTest::addColumn<int>("factor");
        for (int f : {0, 3, 8, -2})
            QTest::addRow("%d", f) << f;
    }

    void downscaleRefusesOtherFactors()
    {
        QFETCH(int, factor);
        Rectifier rectifier;
        QVERIFY(rectifier.setDownscale(2));
        const auto refused = rectifier.setDownscale(factor);
        QVERIFY(!refused);
        const QString message = QString::fromStdString(refused.error());
        QVERIFY2(message.startsWith(QLatin1String("--downscale: ")) && message.contains(QLatin1String("allowed: 1, 2 or 4")),
                 qPrintable(message));
        QCOMPARE(rectifier.downscale(), 2); // the factor before stays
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
