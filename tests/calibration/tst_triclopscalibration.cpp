// Point Grey's Triclops factory calibration: the real file of a Bumblebee2 (read from the shared
// data beside the repository: the file states no licence, so it is not copied into the project),
// the profile made from its stereo settings, the rectified geometry, the B-spline warps and the
// maps they give, the full calibration readCalibration makes of it, and the errors.
#include "core/calibration/CalibrationReader.h"
#include "core/settings/ProfileFile.h"
#include "core/calibration/triclops/TriclopsGeometry.h"
#include "core/calibration/triclops/TriclopsWarp.h"
#include "core/settings/TriclopsProfile.h"

#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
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

// The textbook recursion N_i,p(u), with 0/0 = 0 and the last span closed at the domain's end:
// slow, but independent of the library's in-place version.
double coxDeBoor(const std::vector<double> &t, int i, int p, double u)
{
    if (p == 0) {
        const int n = int(t.size()) - 4;
        if (u >= t[std::size_t(n)])
            return i == n - 1 ? 1.0 : 0.0; // u = 1 belongs to the last non-empty span
        return t[std::size_t(i)] <= u && u < t[std::size_t(i) + 1] ? 1.0 : 0.0;
    }
    double value = 0.0;
    const double a = t[std::size_t(i + p)] - t[std::size_t(i)];
    const double b = t[std::size_t(i + p + 1)] - t[std::size_t(i + 1)];
    if (a > 0.0)
        value += (u - t[std::size_t(i)]) / a * coxDeBoor(t, i, p - 1, u);
    if (b > 0.0)
        value += (t[std::size_t(i + p + 1)] - u) / b * coxDeBoor(t, i + 1, p - 1, u);
    return value;
}

double coefficient(const TriclopsWarp &w, int i, int j)
{
    return w.coefficients[std::size_t(i * w.coefficientsY + j)];
}

// The largest round-trip error, in pixels of a 1024x768 image, of going through warp pair
// `there` and back through `back`, over a grid of normalised points; points whose image under
// `there` leaves the unit square (where `back` is not defined) are left out and counted.
struct RoundTrip {
    double maxPixels = 0.0;
    double meanPixels = 0.0;
    int points = 0;
    int outside = 0;
};

RoundTrip roundTrip(const TriclopsWarp &thereX, const TriclopsWarp &thereY, const TriclopsWarp &backX,
                    const TriclopsWarp &backY, double from, double to)
{
    RoundTrip r;
    double sum = 0.0;
    constexpr int steps = 60;
    for (int a = 0; a <= steps; ++a) {
        for (int b = 0; b <= steps; ++b) {
            const double u = from + (to - from) * a / steps, v = from + (to - from) * b / steps;
            const double U = evaluateTriclopsWarp(thereX, u, v), V = evaluateTriclopsWarp(thereY, u, v);
            if (U < 0.0 || U > 1.0 || V < 0.0 || V > 1.0) {
                ++r.outside;
                continue;
            }
            const double du = (evaluateTriclopsWarp(backX, U, V) - u) * 1024.0;
            const double dv = (evaluateTriclopsWarp(backY, U, V) - v) * 768.0;
            const double e = std::hypot(du, dv);
            r.maxPixels = std::max(r.maxPixels, e);
            sum += e;
            ++r.points;
        }
    }
    r.meanPixels = r.points ? sum / r.points : 0.0;
    return r;
}

float mapAt(const std::vector<float> &map, ImageSize size, int x, int y)
{
    return map[std::size_t(y) * std::size_t(size.width) + std::size_t(x)];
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
        QVERIFY(s.matcher.kind == MatcherKind::Sad); // SAD correlation, without a blind band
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

    // Cox-de Boor on the file's own knot vectors: the weights are the textbook recursion's, sum
    // to 1, and the clamped ends put the surface through its corner coefficients.
    void splineBasis()
    {
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        for (const TriclopsWarp &w : c->warps) {
            QVERIFY2(checkTriclopsWarp(w, c->source), checkTriclopsWarp(w, c->source).error().c_str());
            const int n = w.coefficientsX;
            for (int k = 0; k <= 200; ++k) {
                const double u = k / 200.0;
                const CubicSplineWeights b = cubicSplineWeights(w.knotsX, u);
                QVERIFY(b.first >= 0 && b.first + 3 < n);
                double sum = 0.0;
                for (int a = 0; a < 4; ++a) {
                    QVERIFY(b.weights[std::size_t(a)] >= -1e-12);
                    sum += b.weights[std::size_t(a)];
                    const double expected = coxDeBoor(w.knotsX, b.first + a, 3, u);
                    QVERIFY2(std::abs(b.weights[std::size_t(a)] - expected) < 1e-12,
                             qPrintable(QStringLiteral("warp %1, u %2, function %3").arg(w.id).arg(u).arg(b.first + a)));
                }
                QVERIFY2(std::abs(sum - 1.0) < 1e-12, qPrintable(QString::number(sum, 'g', 17)));
            }
            const CubicSplineWeights start = cubicSplineWeights(w.knotsX, 0.0);
            QCOMPARE(start.first, 0);
            QCOMPARE(start.weights[0], 1.0);
            const CubicSplineWeights end = cubicSplineWeights(w.knotsX, 1.0);
            QCOMPARE(end.first, n - 4);
            QCOMPARE(end.weights[3], 1.0);
            // Outside the domain the parameter is clamped.
            QCOMPARE(cubicSplineWeights(w.knotsX, -0.2).weights[0], 1.0);

            // The corners, and with them the order of the coefficients: x index outer.
            const int ny = w.coefficientsY;
            QVERIFY(std::abs(evaluateTriclopsWarp(w, 0, 0) - coefficient(w, 0, 0)) < 1e-12);
            QVERIFY(std::abs(evaluateTriclopsWarp(w, 0, 1) - coefficient(w, 0, ny - 1)) < 1e-12);
            QVERIFY(std::abs(evaluateTriclopsWarp(w, 1, 0) - coefficient(w, n - 1, 0)) < 1e-12);
            QVERIFY(std::abs(evaluateTriclopsWarp(w, 1, 1) - coefficient(w, n - 1, ny - 1)) < 1e-12);
        }
        // The right camera's forward X warp: its first coefficients are all the left edge (x
        // about 0.04..0.07 of the raw width) from top to bottom; the forward Y warp's first ones
        // run down that edge from 0.1 to 0.95.
        const TriclopsWarp *x = c->warp(0);
        const TriclopsWarp *y = c->warp(1);
        QVERIFY(x && y);
        QCOMPARE(evaluateTriclopsWarp(*x, 0, 0), 0.0655187);
        QCOMPARE(evaluateTriclopsWarp(*x, 0, 1), 0.0616419);
        QVERIFY(std::abs(evaluateTriclopsWarp(*y, 0, 1) - 0.948116) < 1e-12);
        // The inverse warp takes the raw corner outside the rectified image.
        QVERIFY(std::abs(evaluateTriclopsWarp(*c->warp(6), 0, 0) - -0.128663) < 1e-6);
    }

    // Forward (rectified to raw) and inverse (raw to rectified) warps undo each other.
    void warpsRoundTrip_data()
    {
        QTest::addColumn<int>("cameraId");
        QTest::newRow("right camera (Id 0)") << 0;
        QTest::newRow("left camera (Id 2)") << 2;
    }

    void warpsRoundTrip()
    {
        QFETCH(int, cameraId);
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        const auto camera = std::find_if(c->cameras.begin(), c->cameras.end(), [&](const auto &k) { return k.id == cameraId; });
        QVERIFY(camera != c->cameras.end());
        const TriclopsWarp *fx = c->warp(camera->warpX), *fy = c->warp(camera->warpY);
        const TriclopsWarp *ix = c->warp(camera->inverseWarpX), *iy = c->warp(camera->inverseWarpY);
        QVERIFY(fx && fy && ix && iy);

        // Every rectified point lands inside the raw image, so the whole square comes back. The
        // inverse warps are the looser fit, least close at the rectified image's corners.
        const RoundTrip rectified = roundTrip(*fx, *fy, *ix, *iy, 0.0, 1.0);
        const RoundTrip inner = roundTrip(*fx, *fy, *ix, *iy, 0.05, 0.95);
        // Raw points near the border lie outside the rectified image: those are left out.
        const RoundTrip raw = roundTrip(*ix, *iy, *fx, *fy, 0.0, 1.0);
        qInfo("camera %d at 1024x768: inverse(forward(p)) max %.3f px (%.3f px inside a 5 %% margin), mean %.3f px "
              "over %d points; forward(inverse(p)) max %.3f px, mean %.3f px over %d points (%d outside the "
              "rectified image)",
              cameraId, rectified.maxPixels, inner.maxPixels, rectified.meanPixels, rectified.points, raw.maxPixels,
              raw.meanPixels, raw.points, raw.outside);
        QCOMPARE(rectified.outside, 0);
        QVERIFY2(rectified.maxPixels < 2.0, qPrintable(QString::number(rectified.maxPixels)));
        QVERIFY2(inner.maxPixels < 0.5, qPrintable(QString::number(inner.maxPixels)));
        QVERIFY2(rectified.meanPixels < 0.1, qPrintable(QString::number(rectified.meanPixels)));
        QVERIFY(raw.points > 2500); // most of the raw image is seen rectified
        QVERIFY2(raw.maxPixels < 1.0, qPrintable(QString::number(raw.maxPixels)));
        QVERIFY2(raw.meanPixels < 0.1, qPrintable(QString::number(raw.meanPixels)));

        // Read with the other coefficient order (y index outer) the warps do not undo each other:
        // the test can tell the orders apart.
        auto transposed = [](const TriclopsWarp &w) {
            TriclopsWarp t = w;
            for (int i = 0; i < w.coefficientsX; ++i)
                for (int j = 0; j < w.coefficientsY; ++j)
                    t.coefficients[std::size_t(i * w.coefficientsY + j)] = w.coefficients[std::size_t(j * w.coefficientsX + i)];
            return t;
        };
        const RoundTrip wrongOrder =
            roundTrip(transposed(*fx), transposed(*fy), transposed(*ix), transposed(*iy), 0.1, 0.9);
        QVERIFY2(wrongOrder.maxPixels > 20.0, qPrintable(QString::number(wrongOrder.maxPixels)));
    }

    void rectificationMaps_data()
    {
        QTest::addColumn<int>("cameraId");
        QTest::newRow("right camera (Id 0)") << 0;
        QTest::newRow("left camera (Id 2)") << 2;
    }

    void rectificationMaps()
    {
        QFETCH(int, cameraId);
        const auto c = readTriclopsCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        const auto camera = std::find_if(c->cameras.begin(), c->cameras.end(), [&](const auto &k) { return k.id == cameraId; });
        QVERIFY(camera != c->cameras.end());
        const ImageSize size{1024, 768};
        const auto maps = triclopsWarpMaps(*c, *camera, size, TriclopsWarpDirection::RectifiedToRaw);
        QVERIFY2(maps, maps ? "" : maps.error().c_str());
        QVERIFY(maps->size == size);
        QCOMPARE(maps->x.size(), std::size_t(1024 * 768));
        QCOMPARE(maps->y.size(), std::size_t(1024 * 768));

        // The rectified principal point samples the raw image near its middle.
        const Eigen::Vector2d centre = c->imageCentrePixels(size);
        const int cx = int(std::lround(centre.x())), cy = int(std::lround(centre.y()));
        const float rawX = mapAt(maps->x, size, cx, cy), rawY = mapAt(maps->y, size, cx, cy);
        qInfo("camera %d: rectified principal point (%d, %d) samples raw (%.1f, %.1f)", cameraId, cx, cy, rawX, rawY);
        QVERIFY2(std::abs(rawX - 512.0f) < 0.1f * 1024 && std::abs(rawY - 384.0f) < 0.1f * 768,
                 qPrintable(QStringLiteral("%1 %2").arg(rawX).arg(rawY)));

        // The whole rectified image comes from inside the raw one (a zoom past the barrel
        // distortion's curved edges), increasing along a middle row and down a middle column.
        const auto [minX, maxX] = std::minmax_element(maps->x.begin(), maps->x.end());
        const auto [minY, maxY] = std::minmax_element(maps->y.begin(), maps->y.end());
        qInfo("camera %d: raw x %.1f..%.1f, raw y %.1f..%.1f", cameraId, *minX, *maxX, *minY, *maxY);
        QVERIFY(*minX >= 0.0f && *maxX <= 1023.0f && *minY >= 0.0f && *maxY <= 767.0f);
        for (int x = 1; x < size.width; ++x)
            QVERIFY2(mapAt(maps->x, size, x, 384) > mapAt(maps->x, size, x - 1, 384), qPrintable(QString::number(x)));
        for (int y = 1; y < size.height; ++y)
            QVERIFY2(mapAt(maps->y, size, 512, y) > mapAt(maps->y, size, 512, y - 1), qPrintable(QString::number(y)));

        // The whole-map evaluation agrees with the pointwise one (pixel centres normalised).
        const TriclopsWarp &wx = *c->warp(camera->warpX), &wy = *c->warp(camera->warpY);
        for (const auto &[x, y] : {std::pair{0, 0}, std::pair{1023, 767}, std::pair{100, 700}, std::pair{cx, cy}}) {
            const double u = (x + 0.5) / 1024, v = (y + 0.5) / 768;
            QVERIFY(std::abs(mapAt(maps->x, size, x, y) - (evaluateTriclopsWarp(wx, u, v) * 1024 - 0.5)) < 1e-3);
            QVERIFY(std::abs(mapAt(maps->y, size, x, y) - (evaluateTriclopsWarp(wy, u, v) * 768 - 0.5)) < 1e-3);
        }

        // Normalised: at 640x480 the same points, scaled.
        const auto small = triclopsWarpMaps(*c, *camera, ImageSize{640, 480}, TriclopsWarpDirection::RectifiedToRaw);
        QVERIFY2(small, small ? "" : small.error().c_str());
        const float smallX = mapAt(small->x, {640, 480}, 320, 240), smallY = mapAt(small->y, {640, 480}, 320, 240);
        QVERIFY(std::abs((smallX + 0.5f) / 640 - (mapAt(maps->x, size, 512, 384) + 0.5f) / 1024) < 1e-3f);
        QVERIFY(std::abs((smallY + 0.5f) / 480 - (mapAt(maps->y, size, 512, 384) + 0.5f) / 768) < 1e-3f);

        // The inverse maps undo the forward ones at the principal point.
        const auto inverse = triclopsWarpMaps(*c, *camera, size, TriclopsWarpDirection::RawToRectified);
        QVERIFY2(inverse, inverse ? "" : inverse.error().c_str());
        const float backX = mapAt(inverse->x, size, int(std::lround(rawX)), int(std::lround(rawY)));
        QVERIFY2(std::abs(backX - float(cx)) < 1.0f, qPrintable(QString::number(backX)));
    }

    void mapErrors_data()
    {
        QTest::addColumn<QByteArray>("text");
        QTest::addColumn<QSize>("size");
        QTest::addColumn<QStringList>("message");
        const QByteArray &t = m_text;
        QTest::newRow("another aspect ratio") << t << QSize(640, 360)
                                              << QStringList{"1024x768 sensor's aspect ratio", "640x360"};
        QTest::newRow("a camera naming a warp the file lacks")
            << replaced(t, "  Warp 2 3\n", "  Warp 4 3\n") << QSize(1024, 768)
            << QStringList{"camera 2 (left) names forward X warp 4, which the file does not hold"};
        // 64 coefficients as 16x4: the count agrees, the 12 knots do not.
        QTest::newRow("knots that do not fit the coefficients")
            << replaced(t, "  Id 1\n  NumberKnots 12\n  KnotsX 0 0 0 0 0.2 0.4 0.6 0.8 1 1 1 1\n"
                           "  KnotsY 0 0 0 0 0.2 0.4 0.6 0.8 1 1 1 1\n  NumberCoefs 8 8",
                        "  Id 1\n  NumberKnots 12\n  KnotsX 0 0 0 0 0.2 0.4 0.6 0.8 1 1 1 1\n"
                        "  KnotsY 0 0 0 0 0.2 0.4 0.6 0.8 1 1 1 1\n  NumberCoefs 16 4")
            << QSize(1024, 768)
            << QStringList{"warp 1 (Right forward Y warp)", "12 knots in KnotsX, 16 coefficients need 20"};
        // In both forward X warps; the left camera's are checked first.
        QTest::newRow("knots that are not clamped")
            << replaced(t, "  KnotsX 0 0 0 0 0.166667 0.333333 0.5 0.666667 0.833333 1 1 1 1\n  KnotsY",
                        "  KnotsX 0 0 0 0.1 0.166667 0.333333 0.5 0.666667 0.833333 1 1 1 1\n  KnotsY")
            << QSize(1024, 768) << QStringList{"warp 2 (Left forward X warp)", "KnotsX is not clamped"};
        QTest::newRow("no left camera")
            << replaced(t, "  Position -1 0 0", "  Position 0 1 0") << QSize(1024, 768)
            << QStringList{"no left camera"};
    }

    void mapErrors()
    {
        QFETCH(QByteArray, text);
        QFETCH(QSize, size);
        QFETCH(QStringList, message);
        const auto c = parseTriclopsCalibration(text.toStdString(), "camera.cal");
        QVERIFY2(c, c ? "" : c.error().c_str());
        std::string error;
        if (size == QSize(1024, 768)) {
            const auto full = triclopsRawCalibration(*c, text.toStdString());
            QVERIFY(!full);
            error = full.error();
        } else {
            const auto maps = triclopsWarpMaps(*c, *c->rightCamera(), ImageSize{size.width(), size.height()},
                                               TriclopsWarpDirection::RectifiedToRaw);
            QVERIFY(!maps);
            error = maps.error();
        }
        qInfo("%s", error.c_str());
        QVERIFY2(QString::fromStdString(error).startsWith(QLatin1String("camera.cal: ")), error.c_str());
        for (const QString &part : message)
            QVERIFY2(QString::fromStdString(error).contains(part), error.c_str());
    }

    // What --calibration FILE.cal and "Open calibration" get: the geometry at the sensor's size
    // and the warps that rectify its raw frames.
    void readAsCalibration()
    {
        const auto c = readCalibration(kTriclops.toStdString());
        QVERIFY2(c, c ? "" : c.error().c_str());
        QVERIFY(c->imageSize == (ImageSize{1024, 768}));
        QVERIFY2(std::abs(c->focalLength() - 819.45) < 0.01, qPrintable(QString::number(c->focalLength())));
        QVERIFY(std::abs(c->focalLength() - 0.800247 * 1024) < 1e-9);
        QVERIFY(std::abs(c->baseline() - 0.120022) < 1e-9);
        for (const double d : {8.0, 64.0, 120.0})
            QVERIFY(std::abs(c->depthOf(d) - 0.800247 * 1024 * 0.120022 / d) < 1e-9);
        QVERIFY(std::abs(c->reproject(538.3, 402.0, 64.0).z() - c->depthOf(64.0)) < 1e-9);
        QVERIFY(c->warp);
        QCOMPARE(c->warp->fileText(), m_text.toStdString());
        const QString source = QString::fromStdString(c->source);
        QVERIFY2(source.startsWith(kTriclops) && source.contains(QLatin1String("Point Grey's factory calibration"))
                     && source.contains(QLatin1String("raw 1024x768 frames")),
                 qPrintable(source));

        const auto left = c->warp->maps(RectificationWarp::Camera::Left, c->imageSize);
        const auto right = c->warp->maps(RectificationWarp::Camera::Right, c->imageSize);
        QVERIFY(left && right);
        QVERIFY(left->x != right->x); // camera 0 = left is Triclops' camera 2, not its reference

        QVERIFY(c->checkFits(ImageSize{1024, 768}));
        const auto other = c->checkFits(ImageSize{640, 480});
        QVERIFY(!other);
        QVERIFY2(QString::fromStdString(other.error()).contains(QLatin1String("1024x768"))
                     && QString::fromStdString(other.error()).contains(QLatin1String("640x480")),
                 other.error().c_str());

        // Copies share the warp.
        const StereoCalibration copy = *c;
        QCOMPARE(copy.warp.get(), c->warp.get());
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
        // Whole numbers are range-checked where they are read: 0..2147483647 once overflowed into a
        // search range of 16 disparities.
        QTest::newRow("a disparity range to the largest int, line 18")
            << replaced(t, "Disparity 0 64", "Disparity 0 2147483647")
            << QStringLiteral(":18: Disparity: 2147483647 is out of range (0 to 65535)");
        QTest::newRow("a disparity beyond 64 bits, line 18")
            << replaced(t, "Disparity 0 64", "Disparity 0 99999999999999999999")
            << QStringLiteral(":18: Disparity: \"99999999999999999999\" is not a whole number");
        QTest::newRow("a disparity as wide as the processing resolution")
            << replaced(t, "Disparity 0 64", "Disparity 0 320")
            << QStringLiteral("Disparity 0 320 reaches past the 320 columns of Resolution (largest allowed 319)");
        QTest::newRow("a negative processing width, line 10")
            << replaced(t, "Resolution 240 320", "Resolution 240 -320")
            << QStringLiteral(":10: Resolution: -320 is out of range (1 to 65535)");
        QTest::newRow("a sensor wider than any, line 6")
            << replaced(t, "SensorResolution 1024 768", "SensorResolution 4294967296 768")
            << QStringLiteral(":6: SensorResolution: 4294967296 is out of range (1 to 65535)");
        QTest::newRow("a mask wider than the image")
            << replaced(t, "StereoMaskSize 11", "StereoMaskSize 2000")
            << QStringLiteral("StereoMaskSize 2000 and EdgeMaskSize 7 must fit in the 320 columns");
        QTest::newRow("a negative knot count, line 63")
            << replaced(t, "  NumberKnots 13\n", "  NumberKnots -1\n")
            << QStringLiteral(":63: NumberKnots: -1 is out of range (1 to 1028)");
        QTest::newRow("a coefficient count beyond any warp, line 66")
            << replaced(t, "  NumberCoefs 9 9\n", "  NumberCoefs 9 2147483647\n")
            << QStringLiteral(":66: NumberCoefs: 2147483647 is out of range (1 to 1024)");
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
