// Point Grey's Triclops factory calibration: the real file of a Bumblebee2 (read from the shared
// data beside the repository: the file states no licence, so it is not copied into the project),
// the profile made from its stereo settings, the rectified geometry, and the errors.
#include "core/ProfileFile.h"
#include "core/TriclopsCalibration.h"

#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace stereoavoid;

namespace {

const QString kTriclops = STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal";

QByteArray contents(const QString &path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

bool writeFile(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    return file.open(QIODevice::WriteOnly) && file.write(bytes) == bytes.size();
}

// The file's text without the lines that begin with `keyword`.
QByteArray without(const QByteArray &text, const QByteArray &keyword)
{
    QByteArray out;
    for (const QByteArray &line : text.split('\n')) {
        if (!line.trimmed().startsWith(keyword + ' '))
            out += line + '\n';
    }
    return out;
}

QByteArray replaced(const QByteArray &text, const QByteArray &line, const QByteArray &by)
{
    QByteArray out = text;
    return out.replace(line, by);
}

} // namespace

class TestTriclopsCalibration : public QObject
{
    Q_OBJECT

    QByteArray m_text;

private slots:
    void initTestCase()
    {
        if (!QFile::exists(kTriclops))
            QSKIP(qPrintable(QStringLiteral("%1 is not there: the Triclops file is read from the shared data beside "
                                            "the repository (it states no licence, so the project does not copy it)")
                                 .arg(kTriclops)));
        m_text = contents(kTriclops);
        QVERIFY(!m_text.isEmpty());
    }

    void realFile()
    {
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        QCOMPARE(QString::fromStdString(c->source), kTriclops);
        // Identity (the README: BB2-08S2C-38, serial 6323006, 22-Aug-2006).
        QCOMPARE(c->version, std::string("Locarno 3.0"));
        QCOMPARE(c->buildNumber, 3002);
        QCOMPARE(c->product, std::string("bumblebee"));
        QCOMPARE(c->serialNumber, std::uint32_t(6323006));
        QCOMPARE(c->partId, std::string("BB2-08S2C-38"));
        QCOMPARE(c->date, std::string("22-Aug-2006 12:27:21"));
        QVERIFY(c->sensorResolution == (ImageSize{1024, 768}));
        QCOMPARE(c->cameraConfiguration, std::string("2CameraHorizontal"));

        // Geometry: normalised focal length and centre, baseline in metres.
        QCOMPARE(c->focalLengthX, 0.800247);
        QCOMPARE(c->focalLengthY, 1.067);
        QCOMPARE(c->imageCentre.x(), 0.525693);
        QCOMPARE(c->imageCentre.y(), 0.523424);
        QCOMPARE(c->baselineMetres, 0.120022);
        QVERIFY(std::abs(c->focalLengthPixels() - 819.45) < 0.01);  // 819.5 px at 1024
        QVERIFY(std::abs(c->focalLengthPixels(640) - 512.16) < 0.01); // 512 px at 640
        // fy normalised by the height gives the same pixels: square pixels.
        QVERIFY(std::abs(c->focalLengthY * 768 - c->focalLengthPixels()) < 0.1);
        const Eigen::Vector2d centre = c->imageCentrePixels(c->sensorResolution);
        QVERIFY(std::abs(centre.x() - 538.31) < 0.01);
        QVERIFY(std::abs(centre.y() - 401.99) < 0.01);

        // The SDK's stereo settings.
        const TriclopsStereoSettings &s = c->stereo;
        QVERIFY(s.resolution == (ImageSize{320, 240})); // "Resolution 240 320": rows, columns
        QCOMPARE(s.minDisparity, 0);
        QCOMPARE(s.maxDisparity, 64);
        QCOMPARE(s.stereoMaskSize, 11);
        QCOMPARE(s.edgeMaskSize, 7);
        QVERIFY(s.edgeCorrelation);
        QVERIFY(s.lowPass);
        QVERIFY(s.rectify);
        QVERIFY(s.doStereo);
        QVERIFY(!s.subpixel);
        QVERIFY(s.textureValidation);
        QCOMPARE(s.textureThreshold, 1.1);
        QCOMPARE(s.textureMapping, 255);
        QVERIFY(s.uniqueValidation);
        QCOMPARE(s.uniqueThreshold, 0.8);
        QCOMPARE(s.uniqueMapping, 254);
        QVERIFY(s.surfaceValidation);
        QCOMPARE(s.surfaceMapping, 253);
        QCOMPARE(s.surfaceDifference, 1.0);
        QCOMPARE(s.surfaceSize, 200);

        // Cameras: Id 0 is the right one (the reference) at 0 0 0, Id 2 the left one a baseline
        // to its left.
        QCOMPARE(c->cameras.size(), std::size_t(2));
        const TriclopsCamera *right = c->rightCamera();
        const TriclopsCamera *left = c->leftCamera();
        QVERIFY(right && left);
        QCOMPARE(right->id, 0);
        QCOMPARE(right->channel, std::string("red"));
        QCOMPARE(left->id, 2);
        QCOMPARE(left->channel, std::string("green"));
        QVERIFY(left->position.isApprox(Eigen::Vector3d(-1, 0, 0)));
        QCOMPARE(right->warpX, 0);
        QCOMPARE(right->warpY, 1);
        QCOMPARE(right->inverseWarpX, 6);
        QCOMPARE(right->inverseWarpY, 7);
        QCOMPARE(left->warpX, 2);
        QCOMPARE(left->inverseWarpY, 9);

        // Warps: forward and inverse X and Y for each camera, clamped cubic B-spline knots.
        QCOMPARE(c->warps.size(), std::size_t(8));
        for (const TriclopsWarp &w : c->warps) {
            QCOMPARE(w.coefficients.size(), std::size_t(w.coefficientsX * w.coefficientsY));
            QCOMPARE(w.knotsX.size(), std::size_t(w.coefficientsX + 4));
            QCOMPARE(w.knotsX.front(), 0.0);
            QCOMPARE(w.knotsX.back(), 1.0);
        }
        const TriclopsWarp *rightX = c->warp(0);
        QVERIFY(rightX);
        QCOMPARE(rightX->description, std::string("Right forward X warp"));
        QCOMPARE(rightX->coefficientsX, 9);
        QCOMPARE(rightX->coefficients.front(), 0.0655187);
        QCOMPARE(rightX->coefficients.back(), 0.925963);
        const TriclopsWarp *leftInverseY = c->warp(9);
        QVERIFY(leftInverseY);
        QCOMPARE(leftInverseY->description, std::string("Left inverse Y warp"));
        QCOMPARE(leftInverseY->coefficients.size(), std::size_t(64));
    }

    void textFromTheCameraMemory()
    {
        // Read in whole quadlets: the text may end in NULs; a copy may have CRLF lines.
        QByteArray memory = m_text;
        memory.replace("\n", "\r\n");
        memory.append(QByteArray(3, '\0'));
        const auto c = parseTriclopsCalibration(memory.toStdString(), "camera 6323006");
        QVERIFY2(c, c ? "" : c.error().c_str());
        QCOMPARE(c->serialNumber, std::uint32_t(6323006));
        QCOMPARE(c->baselineMetres, 0.120022);
        QCOMPARE(c->warps.size(), std::size_t(8));
        QCOMPARE(c->source, std::string("camera 6323006"));
    }

    void profile_data()
    {
        QTest::addColumn<int>("frameWidth");
        QTest::addColumn<int>("numDisparities");
        QTest::addColumn<int>("blockSize");
        // 0..64 inclusive needs 65 disparities: rounded up to 80.
        QTest::newRow("at Triclops' processing resolution, 320x240") << 0 << 80 << 11;
        QTest::newRow("320-wide frames: the same") << 320 << 80 << 11;
        // Twice the resolution: 0..128 px, a 22 px mask made odd.
        QTest::newRow("640x480 frames: disparities and mask doubled") << 640 << 144 << 23;
    }

    void profile()
    {
        QFETCH(int, frameWidth);
        QFETCH(int, numDisparities);
        QFETCH(int, blockSize);
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        Settings base;
        base.matcher = MatcherParameters::defaultsFor(MatcherKind::SemiGlobal);
        base.decision.threshold = 42.0;
        const Settings s = triclopsProfile(*c, base, frameWidth);
        QVERIFY(s.matcher.kind == MatcherKind::BlockMatching); // SAD correlation
        QCOMPARE(s.matcher.range.minDisparity, 0);
        QCOMPARE(s.matcher.range.numDisparities, numDisparities);
        QVERIFY(s.matcher.range.numDisparities % 16 == 0);
        QVERIFY(s.matcher.range.maxDisparity() >= (frameWidth > 0 ? 64 * frameWidth / 320 : 64));
        QCOMPARE(s.matcher.blockSize, blockSize);
        QVERIFY(s.matcher.blockSize % 2 == 1);
        QVERIFY(s.matcher.preFilterType == PreFilter::XSobel); // EdgeCorrelation on
        QCOMPARE(s.decision.threshold, 42.0);                // decisions are not the camera's
        const auto valid = s.matcher.validate();
        QVERIFY2(valid, valid ? "" : valid.error().c_str());

        // Usable as a profile: it saves and loads back unchanged.
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("triclops.json"));
        const auto saved = saveProfile(path, s, QStringLiteral("Bumblebee2 6323006 (Triclops defaults)"));
        QVERIFY2(saved, saved ? "" : saved.error().c_str());
        const auto loaded = loadProfile(path, Settings{});
        QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
        QVERIFY(loaded->matcher == s.matcher);
    }

    void rectifiedGeometry()
    {
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        const auto g = triclopsRectifiedGeometry(*c, ImageSize{640, 480});
        QVERIFY2(g, g ? "" : g.error().c_str());
        QVERIFY(g->imageSize == (ImageSize{640, 480}));
        QVERIFY(std::abs(g->focalLength() - 512.158) < 0.01);
        QVERIFY(std::abs(g->baseline() - 0.120022) < 1e-9);
        QVERIFY(g->T.isApprox(Eigen::Vector3d(-0.120022, 0, 0)));
        QVERIFY(g->R.isIdentity());
        QCOMPARE(g->D1.size(), Eigen::Index(0));
        QVERIFY(std::abs(g->principalPoint().x() - 336.44) < 0.01);
        // The paper's figure: T = 120 px at 640x480 is about half a metre away.
        QVERIFY(std::abs(g->depthOf(120.0) - 512.158 * 0.120022 / 120.0) < 1e-6);
        // Q gives the same depth as f B / d.
        const Eigen::Vector3d p = g->reproject(400.0, 300.0, 64.0);
        QVERIFY2(std::abs(p.z() - g->depthOf(64.0)) < 1e-9, qPrintable(QString::number(p.z())));
        QVERIFY(std::abs(p.x() - (400.0 - 336.44) * p.z() / 512.158) < 1e-3);
        QVERIFY(g->checkFits(ImageSize{640, 480}));
        QVERIFY(QString::fromStdString(g->source).contains(QLatin1String("already-rectified")));

        // Not for frames of another aspect ratio.
        const auto wide = triclopsRectifiedGeometry(*c, ImageSize{640, 360});
        QVERIFY(!wide);
        QVERIFY2(QString::fromStdString(wide.error()).contains(QLatin1String("640x360")), wide.error().c_str());
    }

    void errors_data()
    {
        QTest::addColumn<QByteArray>("text");
        QTest::addColumn<QString>("message");
        const QByteArray &t = m_text;
        QTest::newRow("a BoofCV stereo.yaml is not a Triclops file")
            << contents(STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard/stereo.yaml")
            << QStringLiteral("not a Triclops calibration file");
        QTest::newRow("plain text") << QByteArray("hello\nworld\n") << QStringLiteral("not a Triclops calibration file");
        QTest::newRow("empty") << QByteArray() << QStringLiteral("empty");
        QTest::newRow("no BaseLine") << without(t, "BaseLine") << QStringLiteral("BaseLine (the baseline in metres) is missing");
        QTest::newRow("no FocalLength") << without(t, "FocalLength") << QStringLiteral("FocalLength");
        QTest::newRow("no Disparity") << without(t, "Disparity") << QStringLiteral("Disparity (the disparity range)");
        QTest::newRow("a focal length that is not a number, line 35")
            << replaced(t, "FocalLength 0.800247 1.067", "FocalLength 0.800247 abc")
            << QStringLiteral(":35: FocalLength: \"abc\" is not a number");
        QTest::newRow("a focal length with one value, line 35")
            << replaced(t, "FocalLength 0.800247 1.067", "FocalLength 0.800247")
            << QStringLiteral(":35: FocalLength needs 2 values, not 1");
        QTest::newRow("an on/off switch, line 11")
            << replaced(t, "LowPass on", "LowPass maybe") << QStringLiteral(":11: LowPass must be on or off");
        QTest::newRow("a warp cut short")
            << replaced(t, "  0.939337 0.930838 0.925963 \n", "\n")
            << QStringLiteral("warp 0 has 78 coefficients, NumberCoefs says 9x9");
        QTest::newRow("a camera never ended")
            << replaced(t, "EndCamera\n\nBeginCamera\n  Id 2", "\nBeginCamera\n  Id 2")
            << QStringLiteral("BeginCamera");
    }

    void errors()
    {
        QFETCH(QByteArray, text);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("camera.cal"));
        QVERIFY(writeFile(path, text));
        const auto c = readTriclopsCalibration(path.toStdString());
        QVERIFY(!c);
        const QString error = QString::fromStdString(c.error());
        qInfo("%s", qPrintable(error));
        QVERIFY2(error.startsWith(path), qPrintable(error));
        QVERIFY2(error.contains(message), qPrintable(error));
    }

    void missingFile()
    {
        const auto c = readTriclopsCalibration("/nonexistent/triclops.cal");
        QVERIFY(!c);
        QVERIFY2(QString::fromStdString(c.error()).startsWith(QLatin1String("/nonexistent/triclops.cal: cannot be opened")),
                 c.error().c_str());
    }
};

QTEST_APPLESS_MAIN(TestTriclopsCalibration)
#include "tst_triclopscalibration.moc"
