// The stereo camera model: depth and disparity, reprojection through Q, the baseline, the
// rectification computed for the Bumblebee2, and whether a calibration fits the frames.
#include "core/calibration/CalibrationReader.h"
#include "core/calibration/StereoCalibration.h"

#include <QTest>

#include <Eigen/Geometry>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>
#include <limits>

using namespace stereoavoid;

namespace {

const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const char *const kBumblebee = STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml";
// OpenCV's stereo_calib output: no image size in it.
const char *const kOpenCvRun = STEREOAVOID_TESTS_DATA "/opencv-chessboard/calibration_run_dparksports/intrinsics.yml";

// An ideal rectified pair built by hand: f = 500 px, B = 0.1 m, 640x480, principal point (320, 240).
StereoCalibration idealPair()
{
    StereoCalibration c;
    c.source = "ideal pair";
    c.imageSize = {640, 480};
    c.K1 << 500, 0, 320, 0, 500, 240, 0, 0, 1;
    c.K2 = c.K1;
    c.T = {-0.1, 0.0, 0.0};
    c.P1 << 500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0;
    c.P2 = c.P1;
    c.P2(0, 3) = -500 * 0.1; // -f B
    c.Q << 1, 0, 0, -320, 0, 1, 0, -240, 0, 0, 0, 500, 0, 0, 1 / 0.1, 0; // Q(3,2) = -1/Tx
    return c;
}

std::expected<StereoCalibration, std::string> calibrationNamed(const QString &name)
{
    if (name == "ideal")
        return idealPair();
    if (name == "bumblebee2")
        return readCalibration(kBumblebee);
    if (name == "opencv run")
        return readCalibration(kOpenCvRun);
    return std::unexpected("no calibration named " + name.toStdString());
}

const char *why(const std::expected<StereoCalibration, std::string> &c)
{
    return c ? "" : c.error().c_str();
}

bool closeTo(double a, double b, double tolerance)
{
    return std::abs(a - b) <= tolerance;
}

} // namespace

class TestStereoCalibration : public QObject
{
    Q_OBJECT

private slots:
    void depthOf_data()
    {
        QTest::addColumn<double>("disparity");
        QTest::addColumn<double>("depth");
        // f B = 50 px m for the ideal pair.
        QTest::newRow("100 px is half a metre") << 100.0 << 0.5;
        QTest::newRow("50 px is one metre") << 50.0 << 1.0;
        QTest::newRow("0.5 px is 100 m") << 0.5 << 100.0;
        QTest::newRow("zero disparity is infinitely far") << 0.0 << kInf;
        QTest::newRow("a negative disparity is infinitely far") << -3.0 << kInf;
        QTest::newRow("an invalid (NaN) disparity stays invalid") << kNaN << kNaN;
    }

    void depthOf()
    {
        QFETCH(double, disparity);
        QFETCH(double, depth);
        const double z = idealPair().depthOf(disparity);
        if (std::isnan(depth))
            QVERIFY2(std::isnan(z), qPrintable(QString::number(z)));
        else if (std::isinf(depth))
            QVERIFY2(std::isinf(z) && z > 0, qPrintable(QString::number(z)));
        else
            QVERIFY2(closeTo(z, depth, 1e-12 * depth), qPrintable(QString::number(z, 'g', 17)));
    }

    void disparityAtInvertsDepthOf_data()
    {
        QTest::addColumn<QString>("calibration");
        QTest::addColumn<double>("depth");
        QTest::newRow("ideal pair, 0.3 m") << "ideal" << 0.3;
        QTest::newRow("ideal pair, 7.5 m") << "ideal" << 7.5;
        QTest::newRow("Bumblebee2, 0.5 m") << "bumblebee2" << 0.5;
        QTest::newRow("Bumblebee2, 40 m") << "bumblebee2" << 40.0;
    }

    void disparityAtInvertsDepthOf()
    {
        QFETCH(QString, calibration);
        QFETCH(double, depth);
        const auto c = calibrationNamed(calibration);
        QVERIFY2(c, why(c));
        const double d = c->disparityAt(depth);
        QVERIFY(d > 0);
        QVERIFY2(closeTo(c->depthOf(d), depth, 1e-12 * depth), qPrintable(QString::number(c->depthOf(d), 'g', 17)));
        QVERIFY(closeTo(d, c->focalLength() * c->baseline() / depth, 1e-12 * d));
    }

    void disparityAtLimits()
    {
        const StereoCalibration c = idealPair();
        QCOMPARE(c.disparityAt(kInf), 0.0);
        QVERIFY(std::isnan(c.disparityAt(0.0)));
        QVERIFY(std::isnan(c.disparityAt(-1.0)));
        QVERIFY(std::isnan(c.disparityAt(kNaN)));
    }

    void baseline()
    {
        StereoCalibration c = idealPair();
        QVERIFY(closeTo(c.baseline(), 0.1, 1e-15));
        // From P2, not from T: a different |T| must not change it.
        c.T = {-0.3, 0.4, 0.0};
        QVERIFY(closeTo(c.baseline(), 0.1, 1e-15));
        // Not rectified yet: the distance between the optical centres.
        c.P2.setZero();
        QVERIFY2(closeTo(c.baseline(), 0.5, 1e-15), qPrintable(QString::number(c.baseline())));
    }

    void bumblebee2()
    {
        const auto c = readCalibration(kBumblebee);
        QVERIFY2(c, why(c));
        // The lenses have f about 525 px. Rectification with alpha 0 (only valid pixels) of this
        // strongly barrel-distorted pair (k1 = -0.36) gives a rectified f of about 494 px, so the
        // paper's T = 120 px is about half a metre (0.494 m).
        QVERIFY2(closeTo(c->K1(0, 0), 525, 1) && closeTo(c->K1(1, 1), 527, 1), "raw focal lengths");
        QVERIFY2(closeTo(c->focalLength(), 494.1, 0.5), qPrintable(QString::number(c->focalLength())));
        QVERIFY2(closeTo(c->baseline(), 0.12004, 1e-3), qPrintable(QString::number(c->baseline(), 'g', 10)));
        const double z = c->depthOf(120.0);
        QVERIFY2(closeTo(z, 0.494, 2e-3), qPrintable(QString::number(z, 'g', 10)));
        QVERIFY(closeTo(z, c->focalLength() * c->baseline() / 120.0, 1e-12));
    }

    void reproject_data()
    {
        QTest::addColumn<QString>("calibration");
        QTest::addColumn<double>("x");
        QTest::addColumn<double>("y");
        QTest::addColumn<double>("disparity");
        QTest::newRow("ideal pair, principal point, 50 px") << "ideal" << 320.0 << 240.0 << 50.0;
        QTest::newRow("ideal pair, top left corner, 10 px") << "ideal" << 0.0 << 0.0 << 10.0;
        QTest::newRow("Bumblebee2, centre, 120 px") << "bumblebee2" << 320.0 << 240.0 << 120.0;
        QTest::newRow("Bumblebee2, bottom right, 7.25 px") << "bumblebee2" << 639.0 << 479.0 << 7.25;
        QTest::newRow("Bumblebee2, left edge, 64 px") << "bumblebee2" << 64.0 << 100.0 << 64.0;
    }

    void reproject()
    {
        QFETCH(QString, calibration);
        QFETCH(double, x);
        QFETCH(double, y);
        QFETCH(double, disparity);
        const auto c = calibrationNamed(calibration);
        QVERIFY2(c, why(c));
        const Eigen::Vector3d p = c->reproject(x, y, disparity);
        const double z = c->depthOf(disparity);
        const Eigen::Vector2d pp = c->principalPoint();
        QVERIFY2(closeTo(p.z(), z, 1e-9 * z), qPrintable(QString("Z %1, depthOf %2").arg(p.z()).arg(z)));
        QVERIFY(closeTo(p.x(), (x - pp.x()) * z / c->focalLength(), 1e-9));
        QVERIFY(closeTo(p.y(), (y - pp.y()) * z / c->focalLength(), 1e-9));
        // And back: the point projects to the pixel through P1.
        const Eigen::Vector3d back = c->P1 * p.homogeneous();
        QVERIFY(closeTo(back.x() / back.z(), x, 1e-9) && closeTo(back.y() / back.z(), y, 1e-9));
    }

    // computeRectification is cv::stereoRectify with zero disparity and alpha 0.
    void computeRectificationMatchesOpenCv()
    {
        const auto c = readCalibration(kBumblebee);
        QVERIFY2(c, why(c));
        cv::Mat k1, d1, k2, d2, r, t;
        cv::eigen2cv(c->K1, k1);
        cv::eigen2cv(c->D1, d1);
        cv::eigen2cv(c->K2, k2);
        cv::eigen2cv(c->D2, d2);
        cv::eigen2cv(c->R, r);
        cv::eigen2cv(c->T, t);
        cv::Mat r1, r2, p1, p2, q;
        cv::stereoRectify(k1, d1, k2, d2, cv::Size(640, 480), r, t, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, 0.0);
        Eigen::Matrix<double, 3, 4> P1, P2;
        Eigen::Matrix3d R1, R2;
        Eigen::Matrix4d Q;
        cv::cv2eigen(r1, R1);
        cv::cv2eigen(r2, R2);
        cv::cv2eigen(p1, P1);
        cv::cv2eigen(p2, P2);
        cv::cv2eigen(q, Q);
        QVERIFY((c->R1 - R1).cwiseAbs().maxCoeff() < 1e-12);
        QVERIFY((c->R2 - R2).cwiseAbs().maxCoeff() < 1e-12);
        QVERIFY((c->P1 - P1).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((c->P2 - P2).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((c->Q - Q).cwiseAbs().maxCoeff() < 1e-9);
        // Zero disparity: both rectified cameras share the principal point.
        QCOMPARE(c->P1(0, 2), c->P2(0, 2));
    }

    void rectifiedRowsAgree_data()
    {
        QTest::addColumn<double>("X");
        QTest::addColumn<double>("Y");
        QTest::addColumn<double>("Z");
        // In the left raw camera frame, metres.
        QTest::newRow("1 m ahead, on the axis") << 0.0 << 0.0 << 1.0;
        QTest::newRow("0.5 m, upper left") << -0.15 << -0.1 << 0.5;
        QTest::newRow("3 m, lower right") << 1.0 << 0.8 << 3.0;
        QTest::newRow("10 m, near the right edge") << 4.5 << -1.0 << 10.0;
        QTest::newRow("60 m, far away") << -12.0 << 5.0 << 60.0;
    }

    // Points seen by both raw (distorted) cameras land on the same rectified row, with the
    // disparity f B / Z.
    void rectifiedRowsAgree()
    {
        QFETCH(double, X);
        QFETCH(double, Y);
        QFETCH(double, Z);
        const auto c = readCalibration(kBumblebee);
        QVERIFY2(c, why(c));
        cv::Mat k1, d1, k2, d2, r, t, r1, r2, p1, p2;
        cv::eigen2cv(c->K1, k1);
        cv::eigen2cv(c->D1, d1);
        cv::eigen2cv(c->K2, k2);
        cv::eigen2cv(c->D2, d2);
        cv::eigen2cv(c->R, r);
        cv::eigen2cv(c->T, t);
        cv::eigen2cv(c->R1, r1);
        cv::eigen2cv(c->R2, r2);
        cv::eigen2cv(c->P1, p1);
        cv::eigen2cv(c->P2, p2);

        const std::vector<cv::Point3d> point{{X, Y, Z}};
        std::vector<cv::Point2d> rawLeft, rawRight;
        cv::Mat rvec;
        cv::Rodrigues(r, rvec);
        cv::projectPoints(point, cv::Mat::zeros(3, 1, CV_64F), cv::Mat::zeros(3, 1, CV_64F), k1, d1, rawLeft);
        cv::projectPoints(point, rvec, t, k2, d2, rawRight);
        for (const cv::Point2d &p : {rawLeft[0], rawRight[0]})
            QVERIFY2(p.x >= 0 && p.y >= 0 && p.x < 640 && p.y < 480, "the point must be seen by both cameras");

        const cv::TermCriteria exact(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15);
        std::vector<cv::Point2d> left, right;
        cv::undistortPoints(rawLeft, left, k1, d1, r1, p1, exact);
        cv::undistortPoints(rawRight, right, k2, d2, r2, p2, exact);

        const double rectifiedZ = (c->R1 * Eigen::Vector3d(X, Y, Z)).z();
        const double expected = c->focalLength() * c->baseline() / rectifiedZ;
        QVERIFY2(closeTo(left[0].y, right[0].y, 1e-6),
                 qPrintable(QString("rows %1 and %2").arg(left[0].y, 0, 'g', 12).arg(right[0].y, 0, 'g', 12)));
        QVERIFY2(closeTo(left[0].x - right[0].x, expected, 1e-6),
                 qPrintable(QString("disparity %1, f B / Z %2").arg(left[0].x - right[0].x, 0, 'g', 12)
                                .arg(expected, 0, 'g', 12)));
        // And through Q, the point comes back where it is in the rectified left frame.
        const Eigen::Vector3d back = c->reproject(left[0].x, left[0].y, left[0].x - right[0].x);
        QVERIFY((back - c->R1 * Eigen::Vector3d(X, Y, Z)).norm() < 1e-6 * Z);
    }

    void checkFits_data()
    {
        QTest::addColumn<QString>("calibration");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<bool>("fits");
        QTest::addColumn<QStringList>("message");
        QTest::newRow("Bumblebee2 at its own 640x480") << "bumblebee2" << 640 << 480 << true << QStringList();
        QTest::newRow("Bumblebee2 at 1024x768")
            << "bumblebee2" << 1024 << 768 << false
            << QStringList{"stereo.yaml", "calibration is for 640x480 images", "the frames are 1024x768"};
        QTest::newRow("Bumblebee2 at half resolution")
            << "bumblebee2" << 320 << 240 << false << QStringList{"stereo.yaml", "640x480", "320x240"};
        QTest::newRow("Bumblebee2 with frames of no size")
            << "bumblebee2" << 0 << 0 << false << QStringList{"stereo.yaml", "no size"};
        QTest::newRow("no size known, 640x480 frames hold the principal point")
            << "opencv run" << 640 << 480 << true << QStringList();
        QTest::newRow("no size known, 1280x960 frames hold the principal point")
            << "opencv run" << 1280 << 960 << true << QStringList();
        QTest::newRow("no size known, principal point outside 320x240")
            << "opencv run" << 320 << 240 << false
            << QStringList{"intrinsics.yml", "no image size", "principal point (328.4, 236.8)", "outside the 320x240"};
    }

    void checkFits()
    {
        QFETCH(QString, calibration);
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(bool, fits);
        QFETCH(QStringList, message);
        const auto c = calibrationNamed(calibration);
        QVERIFY2(c, why(c));
        const auto result = c->checkFits({width, height});
        QCOMPARE(result.has_value(), fits);
        if (fits)
            return;
        const QString text = QString::fromStdString(result.error());
        for (const QString &part : message)
            QVERIFY2(text.contains(part), qPrintable(QString("'%1' not in: %2").arg(part, text)));
    }
};

QTEST_APPLESS_MAIN(TestStereoCalibration)
#include "tst_stereocalibration.moc"
