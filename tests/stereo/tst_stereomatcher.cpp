// Stereo matching scored against Middlebury ground truth, the blind band, and parameter checks.
#include "core/disparity/DisparityReader.h"
#include "core/disparity/DisparityScore.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/StereoMatcher.h"

#include <QTest>

#include <cmath>

using namespace stereoavoid;

namespace {

struct Scene {
    std::string left, right, truth;
    double divisor;
    int numDisparities;
};

Scene scene(const QString &name)
{
    const std::string d = STEREOAVOID_TESTS_DATA;
    if (name == QLatin1String("tsukuba"))
        return {d + "/middlebury-tsukuba/im3.png", d + "/middlebury-tsukuba/im4.png",
                d + "/middlebury-tsukuba/truedisp.row3.col3.pgm", 16, 16};
    if (name == QLatin1String("venus"))
        return {d + "/middlebury-venus/im2.png", d + "/middlebury-venus/im6.png", d + "/middlebury-venus/disp2.pgm", 8, 32};
    return {STEREOAVOID_TESTS_DATA "/middlebury-teddy/im2.png", STEREOAVOID_TESTS_DATA "/middlebury-teddy/im6.png",
            STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png", 4, 64};
}

// OpenCV's samples/cpp/stereo_match.cpp settings, the reference our defaults must match or beat.
MatcherParameters openCvSampleSettings(MatcherKind kind, int numDisparities)
{
    MatcherParameters p;
    p.kind = kind;
    p.range.numDisparities = numDisparities;
    p.blockSize = kind == MatcherKind::BlockMatching ? 9 : 3;
    p.preFilterCap = kind == MatcherKind::BlockMatching ? 31 : 63;
    p.preFilterType = PreFilter::XSobel;
    p.textureThreshold = 10;
    p.uniquenessRatio = kind == MatcherKind::BlockMatching ? 15 : 10;
    p.speckleWindowSize = 100;
    p.speckleRange = kind == MatcherKind::BlockMatching ? 2 : 32; // the sample's 32: 1/16 px for BM, px for SGBM
    p.disp12MaxDiff = 1;
    return p;
}

double badRate(const Scene &s, const MatcherParameters &parameters)
{
    const auto pair = readImagePair(s.left, s.right);
    const auto truth = readDisparityMap(s.truth, DisparityEncoding{s.divisor, 0.0});
    if (!pair || !truth)
        return 2.0;
    StereoMatcher matcher;
    if (!matcher.setParameters(parameters))
        return 3.0;
    const auto disparity = matcher.compute(pair->left, pair->right);
    return disparity ? scoreDisparity(*disparity, *truth, 1.0, 10).badRate() : 4.0;
}

} // namespace

class TestStereoMatcher : public QObject
{
    Q_OBJECT

private slots:
    void middlebury_data()
    {
        QTest::addColumn<QString>("scene");
        QTest::addColumn<int>("kind");
        QTest::addColumn<double>("limit");
        // Bad-pixel rate: |d - truth| > 1 px or no estimate, over known truth, a 10 px border out.
        // Measured with OpenCV 4.6: bm 0.142 / 0.147 / 0.312, sgbm 0.078 / 0.100 / 0.239.
        QTest::newRow("tsukuba, block matching") << "tsukuba" << int(MatcherKind::BlockMatching) << 0.16;
        QTest::newRow("venus, block matching") << "venus" << int(MatcherKind::BlockMatching) << 0.17;
        QTest::newRow("teddy, block matching") << "teddy" << int(MatcherKind::BlockMatching) << 0.33;
        QTest::newRow("tsukuba, semi-global") << "tsukuba" << int(MatcherKind::SemiGlobal) << 0.09;
        QTest::newRow("venus, semi-global") << "venus" << int(MatcherKind::SemiGlobal) << 0.11;
        QTest::newRow("teddy, semi-global") << "teddy" << int(MatcherKind::SemiGlobal) << 0.26;
    }

    void middlebury()
    {
        QFETCH(QString, scene);
        QFETCH(int, kind);
        QFETCH(double, limit);
        const Scene s = ::scene(scene);
        MatcherParameters ours = MatcherParameters::defaultsFor(static_cast<MatcherKind>(kind));
        ours.range.numDisparities = s.numDisparities;
        const double oursRate = badRate(s, ours);
        const double sampleRate = badRate(s, openCvSampleSettings(static_cast<MatcherKind>(kind), s.numDisparities));
        qInfo("%s: bad pixels %.4f with our defaults, %.4f with OpenCV's sample settings", qPrintable(scene), oursRate,
              sampleRate);
        QVERIFY2(oursRate < limit, qPrintable(QString::number(oursRate)));
        QVERIFY2(oursRate <= sampleRate + 1e-9, qPrintable(QStringLiteral("%1 > %2").arg(oursRate).arg(sampleRate)));
    }

    void blindBandIsInvalidAndReported()
    {
        const Scene s = ::scene(QStringLiteral("teddy"));
        const auto pair = readImagePair(s.left, s.right);
        QVERIFY(pair);
        // OpenCV's StereoBM with 256 disparities on a 450 px wide pair.
        StereoMatcher matcher(MatcherParameters::defaultsFor(MatcherKind::BlockMatching));
        const auto d = matcher.compute(pair->left, pair->right);
        QVERIFY(d);
        QCOMPARE(d->blindColumns, 256);
        QCOMPARE(cv::countNonZero(d->validMask().colRange(0, 256)), 0);
        QVERIFY(cv::countNonZero(d->validMask().colRange(256, 450)) > 0);

        MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::BlockMatching);
        p.range = SearchRange{-16, 64};
        QVERIFY(matcher.setParameters(p));
        QCOMPARE(matcher.compute(pair->left, pair->right)->blindColumns, 48);
        // Our SAD matcher, the default, is blind only in the first half block.
        QVERIFY(matcher.setParameters(MatcherParameters{}));
        QCOMPARE(matcher.compute(pair->left, pair->right)->blindColumns, 7);
        QCOMPARE(SearchRange(0, 256).blindColumns(200), 200); // never past the image
    }

    void pixelsAreOpenCvFixedPointOver16()
    {
        const Scene s = ::scene(QStringLiteral("venus"));
        const auto pair = readImagePair(s.left, s.right);
        MatcherParameters p;
        p.range.numDisparities = 32;
        StereoMatcher matcher(p);
        const auto d = matcher.compute(pair->left, pair->right);
        QVERIFY(d);
        const cv::Mat &raw = matcher.fixedPointDisparity();
        int checked = 0;
        for (int y = 0; y < raw.rows; y += 7) {
            for (int x = 40; x < raw.cols; x += 11) {
                const short v = raw.at<short>(y, x);
                if (v < 0) {
                    QVERIFY(std::isnan(d->pixels(y, x)));
                } else {
                    QCOMPARE(d->pixels(y, x), float(v) / 16.0f);
                    ++checked;
                }
            }
        }
        QVERIFY(checked > 1000);
    }

    void settersChangeTheResult()
    {
        const Scene s = ::scene(QStringLiteral("tsukuba"));
        const auto pair = readImagePair(s.left, s.right);
        MatcherParameters p;
        p.range.numDisparities = 16;
        StereoMatcher matcher(p);
        const int loose = cv::countNonZero(matcher.compute(pair->left, pair->right)->validMask());
        p.uniquenessRatio = 60; // far stricter: fewer pixels survive
        QVERIFY(matcher.setParameters(p));
        const int strict = cv::countNonZero(matcher.compute(pair->left, pair->right)->validMask());
        QVERIFY2(strict < loose * 9 / 10, qPrintable(QStringLiteral("%1 vs %2").arg(strict).arg(loose)));
    }

    void rejectedParameters_data()
    {
        QTest::addColumn<int>("blockSize");
        QTest::addColumn<int>("kind");
        QTest::addColumn<int>("p1");
        QTest::addColumn<int>("p2");
        QTest::addColumn<QString>("message");
        QTest::newRow("block of 3 for block matching") << 3 << int(MatcherKind::BlockMatching) << 0 << 0
                                                       << "--block-size: 3 is too small for block matching";
        QTest::newRow("P2 not above P1") << 5 << int(MatcherKind::SemiGlobal) << 800 << 400 << "--p2: 400 must be greater than --p1";
    }

    void rejectedParameters()
    {
        QFETCH(int, blockSize);
        QFETCH(int, kind);
        QFETCH(int, p1);
        QFETCH(int, p2);
        QFETCH(QString, message);
        StereoMatcher matcher;
        MatcherParameters p = MatcherParameters::defaultsFor(static_cast<MatcherKind>(kind));
        p.blockSize = blockSize;
        p.p1 = p1;
        p.p2 = p2;
        const auto result = matcher.setParameters(p);
        QVERIFY(!result);
        QVERIFY2(QString::fromStdString(result.error()).contains(message), result.error().c_str());
        QVERIFY(matcher.parameters() == MatcherParameters{}); // the previous parameters stay
    }

    void mismatchedPairIsAnError()
    {
        StereoMatcher matcher;
        const auto result = matcher.compute(cv::Mat1b(480, 640, uchar(0)), cv::Mat1b(240, 320, uchar(0)));
        QVERIFY(!result);
        QVERIFY(QString::fromStdString(result.error()).contains(QLatin1String("left is 640x480 and right is 320x240")));
    }
};

QTEST_APPLESS_MAIN(TestStereoMatcher)
#include "tst_stereomatcher.moc"
