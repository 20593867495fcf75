// Reading stereo calibrations (BoofCV, OpenCV stereo_calib, ROS camera_info pairs, Point Grey's
// Triclops .cal), writing them, and the messages for files that are missing, empty or wrong.
#include "core/calibration/CalibrationReader.h"
#include "core/calibration/CalibrationWriter.h"
#include "core/calibration/StereoCalibration.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>

using namespace stereoavoid;

namespace {

const QString kBumblebeeSample = STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml";
const QString kBumblebeeData = STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard/stereo.yaml";
const QString kOpenCvRun = STEREOAVOID_TESTS_DATA "/opencv-chessboard/calibration_run_dparksports";
// A real Bumblebee2 factory calibration, read from the shared data (it states no licence).
const QString kTriclops = STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal";

// rightToLeft of the Bumblebee2 stereo.yaml, copied from the file.
Eigen::Matrix3d boofRotation()
{
    Eigen::Matrix3d r;
    r << 0.9999694757041413, -0.002167658916924345, 0.007506591423858594, //
        0.002144760822245101, 0.9999930270271246, 0.0030571061711613945, //
        -0.007513165844052039, -0.003040913011953583, 0.999967152054033;
    return r;
}

Eigen::Vector3d boofTranslationMm()
{
    return {120.04374261980637, 0.8974418603859871, -0.9149583203134171};
}

const char *why(const std::expected<StereoCalibration, std::string> &c)
{
    return c ? "" : c.error().c_str();
}

template <typename A, typename B>
double maxDifference(const A &a, const B &b)
{
    if (a.rows() != b.rows() || a.cols() != b.cols())
        return std::numeric_limits<double>::infinity();
    return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

// A matrix from OpenCV's own output, read with cv::FileStorage directly.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> storedMatrix(const QString &file, const char *key)
{
    cv::FileStorage fs(file.toStdString(), cv::FileStorage::READ);
    cv::Mat m;
    fs[key] >> m;
    Eigen::Matrix<double, Rows, Cols> out = Eigen::Matrix<double, Rows, Cols>::Zero();
    if (m.rows == Rows && m.cols == Cols)
        cv::cv2eigen(m, out);
    return out;
}

bool writeFile(const QString &path, const QByteArray &content)
{
    QFile file(path);
    return file.open(QIODevice::WriteOnly) && file.write(content) == content.size();
}

QByteArray numbers(const double *values, int n)
{
    QByteArray out;
    for (int i = 0; i < n; ++i)
        out += (i ? ", " : "") + QByteArray::number(values[i], 'g', 17);
    return out;
}

template <typename M>
QByteArray rosMatrix(const char *key, const M &m)
{
    const Eigen::Matrix<double, M::RowsAtCompileTime, M::ColsAtCompileTime, Eigen::RowMajor> rowMajor = m;
    return QByteArray(key) + ":\n  rows: " + QByteArray::number(int(m.rows())) + "\n  cols: "
        + QByteArray::number(int(m.cols())) + "\n  data: [" + numbers(rowMajor.data(), int(m.size())) + "]\n";
}

// One camera of a ROS pair as camera_calibration_parsers writes it (no %YAML header).
QByteArray rosCamera(const char *name, ImageSize size, const Eigen::Matrix3d &k, const Eigen::VectorXd &d,
                     const Eigen::Matrix3d &r, const Eigen::Matrix<double, 3, 4> &p)
{
    Eigen::Matrix<double, 1, 5> plumbBob = Eigen::Matrix<double, 1, 5>::Zero();
    plumbBob.head(d.size()) = d.transpose();
    return "image_width: " + QByteArray::number(size.width) + "\nimage_height: " + QByteArray::number(size.height)
        + "\ncamera_name: " + name + "\n" + rosMatrix("camera_matrix", k) + "distortion_model: plumb_bob\n"
        + rosMatrix("distortion_coefficients", plumbBob) + rosMatrix("rectification_matrix", r)
        + rosMatrix("projection_matrix", p);
}

// OpenCV FileStorage text for one matrix.
QByteArray cvMatrix(const char *key, int rows, int cols, std::initializer_list<double> values)
{
    return QByteArray(key) + ": !!opencv-matrix\n   rows: " + QByteArray::number(rows) + "\n   cols: "
        + QByteArray::number(cols) + "\n   dt: d\n   data: [ " + numbers(values.begin(), int(values.size())) + " ]\n";
}

const QByteArray kYamlHeader = "%YAML:1.0\n---\n";
const QByteArray kIntrinsics = cvMatrix("M1", 3, 3, {500, 0, 320, 0, 500, 240, 0, 0, 1})
    + cvMatrix("D1", 1, 5, {-0.1, 0.01, 0, 0, 0}) + cvMatrix("M2", 3, 3, {500, 0, 320, 0, 500, 240, 0, 0, 1})
    + cvMatrix("D2", 1, 5, {-0.1, 0.01, 0, 0, 0});
const QByteArray kExtrinsics = cvMatrix("R", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}) + cvMatrix("T", 3, 1, {-0.1, 0, 0});

void verifySame(const StereoCalibration &a, const StereoCalibration &b, double tolerance)
{
    QVERIFY(a.imageSize == b.imageSize);
    QVERIFY2(maxDifference(a.K1, b.K1) <= tolerance, "K1");
    QVERIFY2(maxDifference(a.D1, b.D1) <= tolerance, "D1");
    QVERIFY2(maxDifference(a.K2, b.K2) <= tolerance, "K2");
    QVERIFY2(maxDifference(a.D2, b.D2) <= tolerance, "D2");
    QVERIFY2(maxDifference(a.R, b.R) <= tolerance, "R");
    QVERIFY2(maxDifference(a.T, b.T) <= tolerance, "T");
    QVERIFY2(maxDifference(a.R1, b.R1) <= tolerance, "R1");
    QVERIFY2(maxDifference(a.R2, b.R2) <= tolerance, "R2");
    QVERIFY2(maxDifference(a.P1, b.P1) <= tolerance, "P1");
    QVERIFY2(maxDifference(a.P2, b.P2) <= tolerance, "P2");
    QVERIFY2(maxDifference(a.Q, b.Q) <= tolerance, "Q");
}

} // namespace

class TestCalibrationReader : public QObject
{
    Q_OBJECT

private slots:
    void boofCv_data()
    {
        QTest::addColumn<QString>("path");
        QTest::newRow("bundled sample (resources/samples)") << kBumblebeeSample;
        QTest::newRow("chessboard data (tests/data)") << kBumblebeeData;
    }

    void boofCv()
    {
        QFETCH(QString, path);
        const auto c = readCalibration(path.toStdString());
        QVERIFY2(c, why(c));
        QCOMPARE(QString::fromStdString(c->source), path);
        QVERIFY(c->imageSize == (ImageSize{640, 480}));

        // Intrinsics exactly as in the file.
        Eigen::Matrix3d k1, k2;
        k1 << 524.6141554796689, 0, 312.4508572809385, 0, 526.9202267407102, 247.40163214599613, 0, 0, 1;
        k2 << 526.437309515818, 0, 318.40405668073225, 0, 528.6524795626539, 245.93504188705572, 0, 0, 1;
        QVERIFY(c->K1 == k1);
        QVERIFY(c->K2 == k2);
        // OpenCV order k1 k2 p1 p2.
        QVERIFY(c->D1 == Eigen::Vector4d(-0.3625365821238732, 0.17532754393079863, 0, 0));
        QVERIFY(c->D2 == Eigen::Vector4d(-0.35299970494414057, 0.16297446727663975, 0, 0));

        // rightToLeft (X_left = R X_right + t, mm) to OpenCV's X_right = R_cv X_left + T_cv, metres.
        const Eigen::Matrix3d r = boofRotation();
        const Eigen::Vector3d expectedT = -r.transpose() * boofTranslationMm() / 1000.0;
        QVERIFY(maxDifference(c->R, r.transpose()) < 1e-15);
        QVERIFY2(maxDifference(c->T, expectedT) < 1e-15, qPrintable(QString::number(c->T.x(), 'g', 17)));
        QVERIFY(std::abs(c->T.x() + 0.120) < 1e-3); // the right camera is 12 cm to the right
        // A left point maps to the right frame and back through BoofCV's transform.
        const Eigen::Vector3d left(0.3, -0.2, 2.0);
        const Eigen::Vector3d right = c->R * left + c->T;
        QVERIFY((r * right + boofTranslationMm() / 1000.0 - left).norm() < 1e-12);

        QVERIFY2(std::abs(c->baseline() - 0.12004) < 1e-3, qPrintable(QString::number(c->baseline(), 'g', 10)));
        QVERIFY(c->P1(0, 0) > 0);
        QVERIFY(c->checkFits({640, 480}));
    }

    // BoofCV's tangential t1 t2 are OpenCV's p1 p2; a third radial term is OpenCV's k3.
    void boofCvDistortionOrder()
    {
        QFile sample(kBumblebeeSample);
        QVERIFY(sample.open(QIODevice::ReadOnly));
        QByteArray text = sample.readAll();
        const QByteArray leftRadial = "    - 0.17532754393079863\n    t1: 0.0\n    t2: 0.0\n";
        QVERIFY(text.contains(leftRadial));
        text.replace(leftRadial, "    - 0.17532754393079863\n    - -0.05\n    t1: 0.001\n    t2: -0.002\n");
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = dir.filePath("stereo.yaml");
        QVERIFY(writeFile(path, text));
        const auto c = readCalibration(path.toStdString());
        QVERIFY2(c, why(c));
        Eigen::VectorXd expected(5);
        expected << -0.3625365821238732, 0.17532754393079863, 0.001, -0.002, -0.05;
        QVERIFY2(c->D1 == expected, qPrintable(QString::number(c->D1.size())));
        QVERIFY(c->D2.size() == 4);
    }

    void openCv_data()
    {
        QTest::addColumn<QString>("path");
        QTest::addColumn<QString>("companion");
        QTest::newRow("named intrinsics.yml") << kOpenCvRun + "/intrinsics.yml" << "extrinsics.yml";
        QTest::newRow("named extrinsics.yml") << kOpenCvRun + "/extrinsics.yml" << "intrinsics.yml";
        QTest::newRow("named the folder") << kOpenCvRun << "extrinsics.yml";
    }

    void openCv()
    {
        QFETCH(QString, path);
        QFETCH(QString, companion);
        const auto c = readCalibration(path.toStdString());
        QVERIFY2(c, why(c));
        const QString source = QString::fromStdString(c->source);
        QVERIFY2(source.contains(companion), qPrintable(source));
        QVERIFY(c->imageSize == ImageSize{}); // stereo_calib stores none

        QVERIFY(c->K1(0, 0) == 5.3398795381629998e+02);
        QVERIFY(c->K1(0, 2) == 3.2838647414615605e+02);
        QVERIFY(c->K2(0, 2) == 3.1377033136474824e+02);
        QCOMPARE(int(c->D1.size()), 14);
        QVERIFY(c->D1(7) == -3.9963356690988139e-01);
        QVERIFY(c->T == Eigen::Vector3d(-3.3427086816617235e+00, 4.6825937962329083e-02, 3.6523404523280288e-03));

        // The stored rectification is used as it is, not recomputed.
        const QString extrinsics = kOpenCvRun + "/extrinsics.yml";
        QVERIFY(c->R == (storedMatrix<3, 3>(extrinsics, "R")));
        QVERIFY(c->R1 == (storedMatrix<3, 3>(extrinsics, "R1")));
        QVERIFY(c->R2 == (storedMatrix<3, 3>(extrinsics, "R2")));
        QVERIFY(c->P1 == (storedMatrix<3, 4>(extrinsics, "P1")));
        QVERIFY(c->P2 == (storedMatrix<3, 4>(extrinsics, "P2")));
        QVERIFY(c->Q == (storedMatrix<4, 4>(extrinsics, "Q")));
        QVERIFY(c->P1(0, 0) == 4.3964859505829611e+02);
        // T is in chessboard squares there: read as given.
        QVERIFY(std::abs(c->baseline() - 1.4697622406427524e+03 / 4.3964859505829611e+02) < 1e-12);
    }

    void openCvNamingsAgree()
    {
        const auto a = readCalibration((kOpenCvRun + "/intrinsics.yml").toStdString());
        const auto b = readCalibration((kOpenCvRun + "/extrinsics.yml").toStdString());
        QVERIFY2(a, why(a));
        QVERIFY2(b, why(b));
        verifySame(*a, *b, 0.0);
    }

    void openCvComputesRectification_data()
    {
        QTest::addColumn<QByteArray>("sizeKeys");
        QTest::newRow("image_width and image_height") << QByteArray("image_width: 640\nimage_height: 480\n");
        QTest::newRow("imageSize [w, h]") << QByteArray("imageSize: [ 640, 480 ]\n");
        QTest::newRow("image_size [w, h]") << QByteArray("image_size: [ 640, 480 ]\n");
    }

    // M1 D1 M2 D2 R T and a size, no R1..Q: rectified with cv::stereoRectify (alpha 0).
    void openCvComputesRectification()
    {
        QFETCH(QByteArray, sizeKeys);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = dir.filePath("calibration.yml");
        QVERIFY(writeFile(path, kYamlHeader + sizeKeys + kIntrinsics + kExtrinsics));
        const auto c = readCalibration(path.toStdString());
        QVERIFY2(c, why(c));
        QVERIFY(c->imageSize == (ImageSize{640, 480}));

        StereoCalibration expected = *c;
        expected.P1.setZero();
        expected.computeRectification();
        QVERIFY(c->P1(0, 0) > 0);
        verifySame(*c, expected, 0.0);
        QVERIFY(std::abs(c->baseline() - 0.1) < 1e-12);
    }

    void rosRoundTrip_data()
    {
        QTest::addColumn<QString>("named");
        QTest::newRow("the folder") << "";
        QTest::newRow("left.yaml") << "left.yaml";
        QTest::newRow("right.yaml") << "right.yaml";
    }

    // A ROS pair written from the Bumblebee2 calibration reads back as the same calibration: R, T
    // and Q are rebuilt from R1 R2 P1 P2.
    void rosRoundTrip()
    {
        QFETCH(QString, named);
        const auto original = readCalibration(kBumblebeeSample.toStdString());
        QVERIFY2(original, why(original));
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const StereoCalibration &o = *original;
        QVERIFY(writeFile(dir.filePath("left.yaml"), rosCamera("bumblebee2/left", o.imageSize, o.K1, o.D1, o.R1, o.P1)));
        QVERIFY(writeFile(dir.filePath("right.yaml"), rosCamera("bumblebee2/right", o.imageSize, o.K2, o.D2, o.R2, o.P2)));

        const QString path = named.isEmpty() ? dir.path() : dir.filePath(named);
        const auto c = readCalibration(path.toStdString());
        QVERIFY2(c, why(c));
        QVERIFY(QString::fromStdString(c->source).contains(named.isEmpty() ? "left.yaml" : named));
        QVERIFY(c->imageSize == o.imageSize);
        QVERIFY(c->K1 == o.K1);
        QVERIFY(c->K2 == o.K2);
        QCOMPARE(int(c->D1.size()), 5); // plumb_bob: k1 k2 p1 p2 k3
        QVERIFY(c->D1.head<4>() == o.D1 && c->D1(4) == 0.0);
        QVERIFY(c->D2.head<4>() == o.D2 && c->D2(4) == 0.0);
        QVERIFY(c->R1 == o.R1 && c->R2 == o.R2 && c->P1 == o.P1 && c->P2 == o.P2);
        QVERIFY2(maxDifference(c->R, o.R) < 1e-12, qPrintable(QString::number(maxDifference(c->R, o.R))));
        QVERIFY2(maxDifference(c->T, o.T) < 1e-12, qPrintable(QString::number(maxDifference(c->T, o.T))));
        QVERIFY2(maxDifference(c->Q, o.Q) < 1e-9, qPrintable(QString::number(maxDifference(c->Q, o.Q))));
        QVERIFY(std::abs(c->baseline() - o.baseline()) < 1e-15);
    }

    void writeReadRoundTrip_data()
    {
        QTest::addColumn<QString>("source");
        QTest::addColumn<QString>("fileName");
        QTest::addColumn<bool>("dropDistortion");
        QTest::newRow("Bumblebee2 to .yml") << kBumblebeeSample << "out.yml" << false;
        QTest::newRow("Bumblebee2 to .yaml") << kBumblebeeSample << "out.yaml" << false;
        QTest::newRow("Bumblebee2 to .xml") << kBumblebeeSample << "out.xml" << false;
        QTest::newRow("OpenCV run (no size, 14 coefficients) to .yml") << kOpenCvRun << "out.yml" << false;
        QTest::newRow("Bumblebee2 without distortion to .yml") << kBumblebeeSample << "out.yml" << true;
    }

    void writeReadRoundTrip()
    {
        QFETCH(QString, source);
        QFETCH(QString, fileName);
        QFETCH(bool, dropDistortion);
        auto original = readCalibration(source.toStdString());
        QVERIFY2(original, why(original));
        if (dropDistortion) {
            original->D1.resize(0);
            original->D2.resize(0);
        }
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const std::string path = dir.filePath(fileName).toStdString();
        const auto written = writeCalibration(*original, path);
        QVERIFY2(written, written ? "" : written.error().c_str());
        const auto c = readCalibration(path);
        QVERIFY2(c, why(c));
        QCOMPARE(c->source, path);
        verifySame(*c, *original, 1e-12);
    }

    void writeToUnwritablePlace()
    {
        const auto written = writeCalibration(StereoCalibration{}, "/nonexistent-folder/calibration.yml");
        QVERIFY(!written);
        QVERIFY2(QString::fromStdString(written.error()).contains("/nonexistent-folder/calibration.yml"),
                 written.error().c_str());
    }

    // The Triclops file is recognised by its content, whatever its name, and written back as
    // the same text (only it holds the warps), so that a recording of raw frames replays rectified.
    void triclopsRoundTrip()
    {
        QFile file(kTriclops);
        if (!file.open(QIODevice::ReadOnly))
            QSKIP(qPrintable(kTriclops + " is not there (shared data beside the repository)"));
        const QByteArray text = file.readAll();
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString named = dir.filePath(QStringLiteral("factory.txt"));
        QVERIFY(writeFile(named, text));
        const auto c = readCalibration(named.toStdString());
        QVERIFY2(c, why(c));
        QVERIFY(c->warp);
        QVERIFY(std::abs(c->focalLength() - 819.45) < 0.01);

        const QString written = dir.filePath(QStringLiteral("calibration.yaml")); // as a recording names it
        const auto saved = writeCalibration(*c, written.toStdString());
        QVERIFY2(saved, saved ? "" : saved.error().c_str());
        QFile back(written);
        QVERIFY(back.open(QIODevice::ReadOnly));
        QCOMPARE(back.readAll(), text);
        const auto again = readCalibration(written.toStdString());
        QVERIFY2(again, why(again));
        QVERIFY(again->warp);
        verifySame(*again, *c, 0.0);
    }

    void triclopsErrors_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QByteArray>("content");
        QTest::addColumn<QStringList>("message");
        QFile file(kTriclops);
        if (!file.open(QIODevice::ReadOnly))
            QSKIP(qPrintable(kTriclops + " is not there (shared data beside the repository)"));
        const QByteArray text = file.readAll();
        const QByteArray header = text.left(text.indexOf("BeginCamera"));
        const QByteArray cameras = text.left(text.indexOf("# Right forward X warp"));

        QTest::newRow("a .cal cut before its cameras")
            << "camera.cal" << header << QStringList{"camera.cal", "no left camera", "Position -1 0 0"};
        QTest::newRow("a .cal cut before its warps")
            << "camera.cal" << cameras
            << QStringList{"camera.cal", "camera 2 (left) names forward X warp 2, which the file does not hold"};
        QTest::newRow("a .cal cut inside a warp")
            << "camera.cal" << text.left(text.indexOf("EndWarp"))
            << QStringList{"camera.cal", "BeginWarp without EndWarp"};
        QTest::newRow("a coefficient that is not a number")
            << "camera.cal" << QByteArray(text).replace("0.0655187", "0.06551x7")
            << QStringList{"camera.cal:", "a coefficient of warp 0, \"0.06551x7\", is not a number"};
        // The same number of coefficients, arranged otherwise: the knots no longer fit.
        QTest::newRow("a warp whose knots do not fit its coefficients")
            << "camera.cal" << QByteArray(text).replace("NumberCoefs 8 8", "NumberCoefs 16 4")
            << QStringList{"camera.cal", "warp 3 (Left forward Y warp)", "12 knots in KnotsX, 16 coefficients need 20"};
        QTest::newRow("a warp too small for a cubic B-spline")
            << "camera.cal" << QByteArray(text).replace("NumberCoefs 9 9", "NumberCoefs 27 3")
            << QStringList{"camera.cal", "warp 2 (Left forward X warp)", "NumberCoefs 27 3 is too few"};
        QTest::newRow("recognised by its content under another name")
            << "calibration.yaml" << cameras << QStringList{"calibration.yaml", "names forward X warp 2"};
        QTest::newRow("a .cal that is not Triclops text")
            << "camera.cal" << QByteArray("%YAML:1.0\nname: chair\n")
            << QStringList{"camera.cal", "not a Triclops calibration file"};
    }

    void triclopsErrors()
    {
        QFETCH(QString, file);
        QFETCH(QByteArray, content);
        QFETCH(QStringList, message);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QVERIFY(writeFile(dir.filePath(file), content));
        const auto c = readCalibration(dir.filePath(file).toStdString());
        QVERIFY2(!c, "a bad calibration must not be read");
        const QString text = QString::fromStdString(c.error());
        qInfo("%s", qPrintable(text));
        QVERIFY2(text.startsWith(dir.filePath(file)), qPrintable(text));
        for (const QString &part : message)
            QVERIFY2(text.contains(part), qPrintable(QString("'%1' not in: %2").arg(part, text)));
    }

    void errors_data()
    {
        QTest::addColumn<QString>("file");          // created in a temporary folder
        QTest::addColumn<QByteArray>("content");    // null: not created
        QTest::addColumn<QString>("name");          // a second file beside it, or empty
        QTest::addColumn<QByteArray>("nameContent");
        QTest::addColumn<QStringList>("message");

        const QByteArray none;
        const auto ros = [](const char *name) {
            return rosCamera(name, {640, 480}, Eigen::Matrix3d{{500, 0, 320}, {0, 500, 240}, {0, 0, 1}},
                             Eigen::VectorXd::Zero(5), Eigen::Matrix3d::Identity(),
                             Eigen::Matrix<double, 3, 4>{{500, 0, 320, 0}, {0, 500, 240, 0}, {0, 0, 1, 0}});
        };
        QFile sample(kBumblebeeSample);
        sample.open(QIODevice::ReadOnly);
        const QByteArray boof = sample.readAll();

        QTest::newRow("missing file") << "absent.yaml" << none << "" << none
                                      << QStringList{"absent.yaml", "file not found"};
        QTest::newRow("empty file") << "empty.yaml" << QByteArray("") << "" << none
                                    << QStringList{"empty.yaml", "file is empty"};
        QTest::newRow("only blank lines") << "blank.yml" << QByteArray("  \n\n\t\n") << "" << none
                                          << QStringList{"blank.yml", "file is empty"};
        QTest::newRow("YAML, but no calibration in it")
            << "scene.yaml" << QByteArray("name: chair\nsize: [1, 2]\n") << "" << none
            << QStringList{"scene.yaml", "no 'M1' matrix (3x3) and not a BoofCV or ROS calibration"};
        // OpenCV's YAML parser never returns on this one: refused before it reads it.
        QTest::newRow("a list at the top, then a word at column 0")
            << "list.yaml" << QByteArray("# a list\n    - 0.17\nt$  - 0.99\n  - 0.003\n") << "" << none
            << QStringList{"list.yaml", "is a list at its top level, not a map of calibration fields"};
        QTest::newRow("a list after a document start")
            << "list2.yaml" << QByteArray("%YAML:1.0\n---\n- 1\n- 2\n") << "" << none
            << QStringList{"list2.yaml", "is a list at its top level"};
        QTest::newRow("dashes and a number at the top, then a negative number")
            << "dashes.yaml" << QByteArray("------------871\n  z: -0.91\n\n") << "" << none
            << QStringList{"dashes.yaml", "is a list at its top level"};
        QTest::newRow("a list item back to a column no block starts at")
            << "indent.yaml" << QByteArray("  radial:\n    - 0.1\n - 0.2\n") << "" << none
            << QStringList{"indent.yaml", "line 3: indented as no YAML block can be"};
        QTest::newRow("deeper after a line that opens no block")
            << "deeper.yaml" << QByteArray("model: pinhole\n  fx: 500\n") << "" << none
            << QStringList{"deeper.yaml", "line 2: indented as no YAML block can be"};
        QTest::newRow("a bracket never closed")
            << "open.yaml" << QByteArray("M1: [ 1, 2,\n  3\nD1: 4\n") << "" << none
            << QStringList{"open.yaml", "line 3: a [ or { is never closed"};
        // OpenCV's XML parser crashed on these (found by fuzzing).
        QTest::newRow("an XML attribute with no value at the end")
            << "crash.xml" << QByteArray("<?xml version=") << "" << none
            << QStringList{"crash.xml", "line 1: not well-formed XML"};
        QTest::newRow("XML cut short")
            << "short.xml" << QByteArray("<?xml version=\"1.0\"?>\n<opencv_storage>\n<M1 type_id=\"opencv-matrix\">") << ""
            << none << QStringList{"short.xml", "not well-formed XML"};
        QTest::newRow("not YAML at all") << "garbage.yml" << QByteArray("{{{ ::: [") << "" << none
                                         << QStringList{"garbage.yml", "cannot be parsed"};
        QTest::newRow("binary data (a JPEG header)")
            << "photo.yml" << QByteArray("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01", 12) << "" << none
            << QStringList{"photo.yml", "is not a text file (it holds bytes that are not UTF-8)"};
        QTest::newRow("M1 is 3x4")
            << "calibration.yml"
            << kYamlHeader + "image_width: 640\nimage_height: 480\n"
                   + cvMatrix("M1", 3, 4, {500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0})
                   + kIntrinsics.mid(kIntrinsics.indexOf("D1:")) + kExtrinsics
            << "" << none << QStringList{"calibration.yml", "'M1' must be 3x3, it is 3x4"};
        QTest::newRow("D1 with 3 coefficients")
            << "calibration.yml"
            << kYamlHeader + "image_width: 640\nimage_height: 480\n" + cvMatrix("D1", 1, 3, {-0.1, 0.01, 0})
                   + kIntrinsics.left(kIntrinsics.indexOf("D1:")) + kIntrinsics.mid(kIntrinsics.indexOf("M2:"))
                   + kExtrinsics
            << "" << none << QStringList{"calibration.yml", "'D1' must have 4, 5, 8, 12 or 14 coefficients, it has 3"};
        QTest::newRow("R is not a rotation")
            << "calibration.yml"
            << kYamlHeader + "image_width: 640\nimage_height: 480\n" + kIntrinsics
                   + cvMatrix("R", 3, 3, {2, 0, 0, 0, 2, 0, 0, 0, 2}) + cvMatrix("T", 3, 1, {-0.1, 0, 0})
            << "" << none << QStringList{"calibration.yml", "'R' is not a rotation matrix"};
        QTest::newRow("no size to compute the rectification")
            << "calibration.yml" << kYamlHeader + kIntrinsics + kExtrinsics << "" << none
            << QStringList{"calibration.yml", "no R1 R2 P1 P2 Q and no image size"};
        QTest::newRow("intrinsics.yml without extrinsics.yml")
            << "intrinsics.yml" << kYamlHeader + kIntrinsics << "" << none
            << QStringList{"intrinsics.yml", "no 'R' and 'T' and extrinsics.yml not found beside it"};
        QTest::newRow("extrinsics.yml without intrinsics.yml")
            << "extrinsics.yml" << kYamlHeader + kExtrinsics << "" << none
            << QStringList{"extrinsics.yml", "intrinsics.yml not found beside it"};
        QTest::newRow("ROS left.yaml without right.yaml") << "left.yaml" << ros("left") << "" << none
                                                          << QStringList{"left.yaml", "right.yaml not found beside it"};
        QTest::newRow("ROS right.yaml without left.yaml") << "right.yaml" << ros("right") << "" << none
                                                          << QStringList{"right.yaml", "left.yaml not found beside it"};
        QTest::newRow("ROS pair whose right camera has no baseline")
            << "left.yaml" << ros("left") << "right.yaml" << ros("right") << QStringList{"right.yaml", "no baseline"};
        QTest::newRow("ROS camera_matrix with 8 values")
            << "left.yaml" << QByteArray(ros("left")).replace("data: [500, 0, 320, 0, 500, 240, 0, 0, 1]",
                                                              "data: [500, 0, 320, 0, 500, 240, 0, 0]")
            << "right.yaml" << ros("right") << QStringList{"left.yaml", "'camera_matrix' data does not hold 3x3 values"};
        QTest::newRow("ROS fisheye model")
            << "left.yaml" << QByteArray(ros("left")).replace("plumb_bob", "equidistant") << "right.yaml"
            << ros("right") << QStringList{"left.yaml", "distortion model 'equidistant' is not supported"};
        QTest::newRow("BoofCV rotation with 8 values")
            << "stereo.yaml" << QByteArray(boof).replace("  - 0.999967152054033\n", "") << "" << none
            << QStringList{"stereo.yaml", "'rightToLeft.rotation' must hold 9 values"};
        QTest::newRow("BoofCV without a focal length")
            << "stereo.yaml" << QByteArray(boof).replace("    fx: 526.437309515818\n", "") << "" << none
            << QStringList{"stereo.yaml", "'right.pinhole.fx' is missing or not a number"};
        QTest::newRow("folder without a calibration") << "empty-folder/" << none << "" << none
                                                      << QStringList{"empty-folder", "folder holds no"};

        // Whole numbers are range-checked before anything is computed from them. FileStorage wraps
        // numbers beyond 32 bits round (4294967936 would read as 640), so those are found in the text.
        const QByteArray openCv = kYamlHeader + "image_width: 640\nimage_height: 480\n" + kIntrinsics + kExtrinsics;
        QTest::newRow("OpenCV image_width beyond 32 bits, line 3")
            << "calibration.yml" << QByteArray(openCv).replace("image_width: 640", "image_width: 4294967936") << ""
            << none << QStringList{"calibration.yml", "line 3: 4294967936 is too large for a whole number"};
        QTest::newRow("OpenCV image_width beyond any camera")
            << "calibration.yml" << QByteArray(openCv).replace("image_width: 640", "image_width: 100000") << ""
            << none << QStringList{"calibration.yml", "'image_width' is 100000, not within 0..65535"};
        QTest::newRow("OpenCV matrix rows beyond any matrix")
            << "calibration.yml" << QByteArray(openCv).replace("M1: !!opencv-matrix\n   rows: 3\n   cols: 3",
                                                               "M1: !!opencv-matrix\n   rows: 100000\n   cols: 100000")
            << "" << none << QStringList{"calibration.yml", "'M1.rows' is 100000, not within 0..65535"};
        QTest::newRow("ROS image_height negative beyond 32 bits")
            << "left.yaml" << QByteArray(ros("left")).replace("image_height: 480", "image_height: -4294966816")
            << "right.yaml" << ros("right") << QStringList{"left.yaml", "line 2: -4294966816 is too large"};
        QTest::newRow("ROS camera_matrix rows beyond any matrix")
            << "left.yaml" << QByteArray(ros("left")).replace("camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 70000")
            << "right.yaml" << ros("right") << QStringList{"left.yaml", "'camera_matrix.rows' is 70000, not within 0..65535"};
        QTest::newRow("BoofCV width beyond 32 bits")
            << "stereo.yaml" << QByteArray(boof).replace("    width: 640\n", "    width: 4294967936\n") << "" << none
            << QStringList{"stereo.yaml", "line 8: 4294967936 is too large for a whole number"};
        QTest::newRow("BoofCV height beyond any camera")
            << "stereo.yaml" << QByteArray(boof).replace("    height: 480\n", "    height: 1000000\n") << "" << none
            << QStringList{"stereo.yaml", "'left.pinhole.height' is 1000000, not within 1..65535"};
    }

    // A file cut anywhere, or bytes that are no calibration, give a message naming the file (or,
    // cut where nothing that is read is lost, the same calibration), never a throw or a crash.
    void truncatedAndGarbage_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QByteArray>("content");
        QTest::addColumn<QString>("name"); // a second file beside it, or empty
        QTest::addColumn<QByteArray>("nameContent");
        const auto ros = [](const char *name, double tx) {
            return rosCamera(name, {640, 480}, Eigen::Matrix3d{{500, 0, 320}, {0, 500, 240}, {0, 0, 1}},
                             Eigen::VectorXd::Zero(5), Eigen::Matrix3d::Identity(),
                             Eigen::Matrix<double, 3, 4>{{500, 0, 320, tx}, {0, 500, 240, 0}, {0, 0, 1, 0}});
        };
        QFile sample(kBumblebeeSample);
        QVERIFY(sample.open(QIODevice::ReadOnly));
        QTest::newRow("BoofCV stereo.yaml") << "stereo.yaml" << sample.readAll() << "" << QByteArray();
        QTest::newRow("OpenCV calibration.yml")
            << "calibration.yml" << kYamlHeader + "image_width: 640\nimage_height: 480\n" + kIntrinsics + kExtrinsics
            << "" << QByteArray();
        QTest::newRow("ROS left.yaml") << "left.yaml" << ros("left", 0.0) << "right.yaml" << ros("right", -60.0);
        QFile triclops(kTriclops);
        if (triclops.open(QIODevice::ReadOnly))
            QTest::newRow("Triclops camera.cal") << "camera.cal" << triclops.readAll() << "" << QByteArray();
    }

    void truncatedAndGarbage()
    {
        QFETCH(QString, file);
        QFETCH(QByteArray, content);
        QFETCH(QString, name);
        QFETCH(QByteArray, nameContent);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = dir.filePath(file);
        if (!name.isEmpty())
            QVERIFY(writeFile(dir.filePath(name), nameContent));
        QVERIFY(writeFile(path, content));
        const auto whole = readCalibration(path.toStdString());
        QVERIFY2(whole, why(whole));

        // "" when fine, else what is wrong. A cut file that still reads must read as the whole one.
        const auto check = [&](const QByteArray &bytes, bool cut) -> QString {
            if (!writeFile(path, bytes))
                return QStringLiteral("cannot write");
            const auto c = readCalibration(path.toStdString());
            if (!c) {
                const QString message = QString::fromStdString(c.error());
                return message.startsWith(dir.path()) ? QString() : QStringLiteral("does not name the file: ") + message;
            }
            const double difference = std::max({maxDifference(c->K1, whole->K1), maxDifference(c->K2, whole->K2),
                                                maxDifference(c->D1, whole->D1), maxDifference(c->D2, whole->D2),
                                                maxDifference(c->R, whole->R), maxDifference(c->T, whole->T)});
            if (cut && (!(c->imageSize == whole->imageSize) || difference > 0.0))
                return QStringLiteral("read as another calibration (values differ by %1)").arg(difference);
            return {};
        };
        // Every cut through the first lines, then every 7th byte.
        for (qsizetype cut = 0; cut < content.size(); cut += cut < 200 ? 1 : 7) {
            const QString problem = check(content.left(cut), true);
            QVERIFY2(problem.isEmpty(), qPrintable(QStringLiteral("cut at byte %1: %2").arg(cut).arg(problem)));
        }
        cv::RNG rng(7);
        for (int round = 0; round < 50; ++round) {
            QByteArray garbage = content.left(rng.uniform(1, int(content.size())));
            for (int i = 0; i < 8; ++i) // a few bytes overwritten at random
                garbage[rng.uniform(0, int(garbage.size()))] = static_cast<char>(rng.uniform(0, 256));
            const QString problem = check(garbage, false);
            QVERIFY2(problem.isEmpty(), qPrintable(QStringLiteral("garbage round %1: %2").arg(round).arg(problem)));
        }
    }

    void errors()
    {
        QFETCH(QString, file);
        QFETCH(QByteArray, content);
        QFETCH(QString, name);
        QFETCH(QByteArray, nameContent);
        QFETCH(QStringList, message);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        if (file.endsWith('/'))
            QVERIFY(QDir(dir.path()).mkpath(file));
        if (!content.isNull())
            QVERIFY(writeFile(dir.filePath(file), content));
        if (!name.isEmpty())
            QVERIFY(writeFile(dir.filePath(name), nameContent));

        const auto c = readCalibration(dir.filePath(file).toStdString());
        QVERIFY2(!c, "a bad calibration must not be read");
        const QString text = QString::fromStdString(c.error());
        QVERIFY2(text.startsWith(dir.path()), qPrintable(text)); // names the file with its folder
        for (const QString &part : message)
            QVERIFY2(text.contains(part), qPrintable(QString("'%1' not in: %2").arg(part, text)));
    }
};

QTEST_APPLESS_MAIN(TestCalibrationReader)
#include "tst_calibrationreader.moc"
