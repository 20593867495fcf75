// SadBlockMatcher: disparities right up to the left edge where the right camera sees the point,
// invalid where it cannot, StereoBM's results where StereoBM searches, one output from every
// kernel, Middlebury scores against StereoBM, the blind band, and parameter checks.
#include "core/disparity/DisparityReader.h"
#include "core/disparity/DisparityScore.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/sad/SadBlockMatcher.h"
#include "core/stereo/StereoMatcher.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <QTest>

#include <cmath>

using namespace stereoavoid;

namespace {

// A plane at constant disparity: left(x) = texture(x), right(x) = texture(x + d), so a left
// pixel is seen by the right camera at x - d, and not at all for x < d.
struct Pair {
    cv::Mat left, right;
};

Pair planeAt(int disparity, int width, int height, std::uint64_t seed)
{
    cv::Mat1b texture(height, width + disparity);
    cv::RNG rng(seed);
    rng.fill(texture, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture, texture, cv::Size(3, 3), 0.8); // camera-like, not pure noise
    return {texture.colRange(0, width).clone(), texture.colRange(disparity, disparity + width).clone()};
}

Pair randomPair(cv::Size size, std::uint64_t seed)
{
    Pair p{cv::Mat1b(size), cv::Mat1b(size)};
    cv::RNG rng(seed);
    rng.fill(p.left, cv::RNG::UNIFORM, 0, 256);
    // The right view: the left one shifted by a few disparities and noised, so matches exist.
    cv::Mat1b shifted(size, uchar(0));
    p.left.colRange(std::min(12, size.width - 1), size.width).copyTo(shifted.colRange(0, size.width - std::min(12, size.width - 1)));
    cv::Mat1b noise(size);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 24);
    cv::add(shifted, noise, p.right);
    cv::GaussianBlur(p.left, p.left, cv::Size(3, 3), 0.7);
    cv::GaussianBlur(p.right, p.right, cv::Size(3, 3), 0.7);
    return p;
}

MatcherParameters sadParameters(int numDisparities, int blockSize)
{
    MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
    p.range.numDisparities = numDisparities;
    p.blockSize = blockSize;
    return p;
}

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

// Tolerances, named. Where StereoBM searches, our costs and rules are StereoBM's, so the maps are
// equal bit for bit with the left-right check and speckle filter off; with them on (ours checks
// against the right image's own best match, StereoBM only among the left pixels it matched), the
// bad-pixel rate must still be no worse.
constexpr double kNoWorse = 1e-9;
// Where the band hides a real part of the scene (Venus, Teddy), the whole image must gain clearly.
constexpr double kBandGain = 0.02;

} // namespace

class TestSadBlockMatcher : public QObject
{
    Q_OBJECT

private slots:
    void farPlaneIsMatchedNearTheLeftEdge()
    {
        const Pair pair = planeAt(20, 320, 96, 1);
        SadBlockMatcher matcher(sadParameters(64, 9));
        const auto d = matcher.compute(pair.left, pair.right);
        QVERIFY2(d, d ? "" : d.error().c_str());
        int valid = 0, wrong = 0, total = 0;
        for (int y = 9; y < d->height() - 9; ++y) {
            for (int x = 30; x <= 100; ++x) {
                ++total;
                const float v = d->pixels(y, x);
                if (std::isnan(v))
                    continue;
                ++valid;
                if (std::abs(v - 20.0f) >= 1.0f)
                    ++wrong;
            }
        }
        QCOMPARE(wrong, 0);
        QVERIFY2(valid >= total * 95 / 100, qPrintable(QStringLiteral("%1 of %2 valid").arg(valid).arg(total)));

        // StereoBM with the same settings has nothing in columns < 64.
        MatcherParameters p = sadParameters(64, 9);
        p.kind = MatcherKind::BlockMatching;
        StereoMatcher bm(p);
        const auto b = bm.compute(pair.left, pair.right);
        QVERIFY(b);
        QCOMPARE(cv::countNonZero(b->validMask().colRange(0, 64)), 0);
    }

    void nearPlaneOutOfTheRightViewIsInvalid()
    {
        // A near plane at d = 200: left columns < 200 are not in the right image at all.
        const Pair pair = planeAt(200, 400, 72, 2);
        SadBlockMatcher matcher(sadParameters(256, 9));
        const auto d = matcher.compute(pair.left, pair.right);
        QVERIFY(d);
        int invisibleValid = 0;
        for (int y = 0; y < d->height(); ++y)
            for (int x = 0; x < 200; ++x)
                invisibleValid += std::isnan(d->pixels(y, x)) ? 0 : 1;
        QCOMPARE(invisibleValid, 0); // invalid, never a wrong disparity

        int visible = 0, right = 0;
        for (int y = 9; y < d->height() - 9; ++y) {
            for (int x = 210; x < 390; ++x) {
                ++visible;
                const float v = d->pixels(y, x);
                right += !std::isnan(v) && std::abs(v - 200.0f) < 1.0f ? 1 : 0;
            }
        }
        QVERIFY2(right >= visible * 95 / 100, qPrintable(QStringLiteral("%1 of %2").arg(right).arg(visible)));
    }

    void everyKernelGivesTheSameOutput_data()
    {
        QTest::addColumn<int>("minDisparity");
        QTest::addColumn<int>("numDisparities");
        QTest::addColumn<int>("blockSize");
        QTest::addColumn<int>("uniqueness");
        QTest::addColumn<int>("leftRight");
        QTest::addColumn<bool>("normalized");
        QTest::addColumn<QSize>("size");
        QTest::newRow("defaults: 256 disparities, block 15") << 0 << 256 << 15 << 15 << 1 << false << QSize(320, 96);
        QTest::newRow("block 5, no uniqueness, no left-right check") << 0 << 64 << 5 << 0 << -1 << false << QSize(200, 80);
        QTest::newRow("normalised pre-filter, block 21") << 0 << 48 << 21 << 10 << 2 << true << QSize(160, 120);
        QTest::newRow("negative minimum disparity") << -24 << 64 << 9 << 15 << 1 << false << QSize(180, 64);
        QTest::newRow("range wider than the image") << 8 << 512 << 7 << 15 << 0 << false << QSize(150, 50);
        QTest::newRow("range not a multiple of 32") << 3 << 80 << 11 << 5 << 1 << false << QSize(211, 77);
        QTest::newRow("wide left-right tolerance") << 0 << 128 << 9 << 15 << 5 << false << QSize(240, 64);
    }

    void everyKernelGivesTheSameOutput()
    {
        QFETCH(int, minDisparity);
        QFETCH(int, numDisparities);
        QFETCH(int, blockSize);
        QFETCH(int, uniqueness);
        QFETCH(int, leftRight);
        QFETCH(bool, normalized);
        QFETCH(QSize, size);
        const Pair pair = randomPair(cv::Size(size.width(), size.height()), 7);
        MatcherParameters p = sadParameters(numDisparities, blockSize);
        p.range.minDisparity = minDisparity;
        p.uniquenessRatio = uniqueness;
        p.disp12MaxDiff = leftRight;
        p.preFilterType = normalized ? PreFilter::NormalizedResponse : PreFilter::XSobel;
        SadBlockMatcher matcher;
        QVERIFY(matcher.setParameters(p));

        matcher.setUseSimd(false);
        QVERIFY(matcher.compute(pair.left, pair.right));
        const cv::Mat scalar = matcher.fixedPointDisparity().clone();
        QCOMPARE(matcher.lastRunVectorBytes(), 0);
        QCOMPARE(scalar.type(), CV_16S);

        // Every vector width this machine has (AVX-512, AVX2, the baseline) against the scalar one.
        matcher.setUseSimd(true);
        QList<int> widths;
        for (int limit : {64, 32, 16}) {
            matcher.setMaxVectorBytes(limit);
            QVERIFY(matcher.compute(pair.left, pair.right));
            QVERIFY(matcher.lastRunVectorBytes() <= std::max(limit, 16));
            if (widths.contains(matcher.lastRunVectorBytes()))
                continue;
            widths.append(matcher.lastRunVectorBytes());
            QCOMPARE(cv::countNonZero(matcher.fixedPointDisparity() != scalar), 0);
        }
        QCOMPARE(widths.first(), SadBlockMatcher::widestVectorBytes());
        qInfo("vector kernels: %s bytes", qPrintable(QString::number(widths.size()) + " widths, widest " + QString::number(widths.first())));
        QVERIFY(cv::countNonZero(scalar >= minDisparity * 16) > int(scalar.total() / 20)); // not trivially empty
    }

    void equalsStereoBmWhereStereoBmSearches_data()
    {
        QTest::addColumn<bool>("normalized");
        QTest::addColumn<int>("blockSize");
        QTest::newRow("x-Sobel, block 9") << false << 9;
        QTest::newRow("normalised response, block 15") << true << 15;
    }

    void equalsStereoBmWhereStereoBmSearches()
    {
        QFETCH(bool, normalized);
        QFETCH(int, blockSize);
        const Scene s = scene(QStringLiteral("tsukuba"));
        const auto pair = readImagePair(s.left, s.right);
        QVERIFY(pair);
        cv::Mat left, right;
        cv::cvtColor(pair->left, left, cv::COLOR_BGR2GRAY);
        cv::cvtColor(pair->right, right, cv::COLOR_BGR2GRAY);
        MatcherParameters p = sadParameters(32, blockSize);
        p.preFilterType = normalized ? PreFilter::NormalizedResponse : PreFilter::XSobel;
        p.disp12MaxDiff = -1;
        p.speckleWindowSize = 0;
        SadBlockMatcher sad(p);
        QVERIFY(sad.compute(left, right));
        auto bm = cv::StereoBM::create(32, blockSize);
        bm->setPreFilterType(normalized ? cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE : cv::StereoBM::PREFILTER_XSOBEL);
        bm->setTextureThreshold(p.textureThreshold);
        bm->setUniquenessRatio(p.uniquenessRatio);
        bm->setDisp12MaxDiff(-1);
        bm->setSpeckleWindowSize(0);
        cv::Mat expected;
        bm->compute(left, right, expected);
        const int firstSearched = 31 + blockSize / 2; // StereoBM's valid region starts here
        const cv::Mat ours = sad.fixedPointDisparity().colRange(firstSearched, left.cols);
        const cv::Mat theirs = expected.colRange(firstSearched, left.cols);
        QCOMPARE(cv::countNonZero(ours != theirs), 0);
        QVERIFY(cv::countNonZero(theirs >= 0) > int(theirs.total() / 2));
    }

    void middleburyNoWorseThanStereoBm_data()
    {
        QTest::addColumn<QString>("scene");
        QTest::addColumn<bool>("bandMatters");
        // Tsukuba's 16-column band lies mostly in the 10 px border that scoring leaves out.
        QTest::newRow("tsukuba, 16 disparities") << "tsukuba" << false;
        QTest::newRow("venus, 32 disparities") << "venus" << true;
        QTest::newRow("teddy, 64 disparities") << "teddy" << true;
    }

    void middleburyNoWorseThanStereoBm()
    {
        QFETCH(QString, scene);
        QFETCH(bool, bandMatters);
        const Scene s = ::scene(scene);
        const auto pair = readImagePair(s.left, s.right);
        const auto truth = readDisparityMap(s.truth, DisparityEncoding{s.divisor, 0.0});
        QVERIFY(pair && truth);
        MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::BlockMatching);
        p.range.numDisparities = s.numDisparities;
        StereoMatcher bm(p);
        p.kind = MatcherKind::Sad;
        StereoMatcher sad(p);
        const auto dBm = bm.compute(pair->left, pair->right);
        const auto dSad = sad.compute(pair->left, pair->right);
        QVERIFY(dBm && dSad);
        const int band = p.range.minDisparity + p.range.numDisparities;
        const double bmWhole = scoreDisparity(*dBm, *truth).badRate();
        const double sadWhole = scoreDisparity(*dSad, *truth).badRate();
        const double bmPast = scoreDisparity(*dBm, *truth, 1.0, 10, band).badRate();
        const double sadPast = scoreDisparity(*dSad, *truth, 1.0, 10, band).badRate();
        qInfo("%s bad pixels: whole image bm %.4f sad %.4f; past the band bm %.4f sad %.4f", qPrintable(scene), bmWhole,
              sadWhole, bmPast, sadPast);
        QVERIFY2(sadWhole <= bmWhole + kNoWorse, qPrintable(QStringLiteral("%1 > %2").arg(sadWhole).arg(bmWhole)));
        QVERIFY2(sadPast <= bmPast + kNoWorse, qPrintable(QStringLiteral("%1 > %2").arg(sadPast).arg(bmPast)));
        if (bandMatters)
            QVERIFY2(sadWhole < bmWhole - kBandGain, qPrintable(QStringLiteral("%1 vs %2").arg(sadWhole).arg(bmWhole)));
    }

    void leftRightCheckRemovesMostlyWrongPixels()
    {
        const Scene s = scene(QStringLiteral("teddy"));
        const auto pair = readImagePair(s.left, s.right);
        const auto truth = readDisparityMap(s.truth, DisparityEncoding{s.divisor, 0.0});
        QVERIFY(pair && truth);
        MatcherParameters p = sadParameters(64, 15);
        p.speckleWindowSize = 0;
        p.disp12MaxDiff = -1;
        SadBlockMatcher matcher(p);
        const DisparityMap unchecked = *matcher.compute(pair->left, pair->right);
        p.disp12MaxDiff = 1;
        QVERIFY(matcher.setParameters(p));
        const DisparityMap checked = *matcher.compute(pair->left, pair->right);
        int removed = 0, removedWrong = 0;
        for (int y = 0; y < truth->height(); ++y) {
            for (int x = 0; x < truth->width(); ++x) {
                const float u = unchecked.pixels(y, x), c = checked.pixels(y, x), t = truth->pixels(y, x);
                QVERIFY(std::isnan(c) || c == u); // the check only removes
                if (std::isnan(u) || !std::isnan(c) || std::isnan(t))
                    continue;
                ++removed;
                removedWrong += std::abs(u - t) > 1.0f ? 1 : 0;
            }
        }
        qInfo("left-right check removed %d pixels with known truth, %d of them wrong", removed, removedWrong);
        QVERIFY(removed > 1000);
        QVERIFY2(removedWrong * 2 > removed, qPrintable(QStringLiteral("%1 of %2").arg(removedWrong).arg(removed)));
    }

    // A wider tolerance only adds candidates, so it keeps every pixel a narrower one keeps; one as
    // wide as the range accepts everything. Each tolerance keeps its own number of cost rows.
    void leftRightCheckWidensWithItsTolerance()
    {
        const Scene s = scene(QStringLiteral("teddy"));
        const auto pair = readImagePair(s.left, s.right);
        QVERIFY(pair);
        MatcherParameters p = sadParameters(64, 15);
        p.speckleWindowSize = 0;
        const auto validWith = [&](int tolerance) {
            p.disp12MaxDiff = tolerance;
            SadBlockMatcher matcher(p);
            return matcher.compute(pair->left, pair->right)->validMask();
        };
        const cv::Mat none = validWith(-1), one = validWith(1), five = validWith(5), all = validWith(64);
        QCOMPARE(cv::countNonZero(one & ~five), 0);
        QCOMPARE(cv::countNonZero(five & ~none), 0);
        QCOMPARE(cv::countNonZero(all != none), 0);
        QVERIFY(cv::countNonZero(five) > cv::countNonZero(one)); // the tolerance matters here
        QVERIFY(cv::countNonZero(none) > cv::countNonZero(five));
    }

    void blindColumns()
    {
        MatcherParameters p = sadParameters(256, 15);
        QCOMPARE(SadBlockMatcher::blindColumns(p, 640), 7);
        p.range.minDisparity = 16;
        QCOMPARE(SadBlockMatcher::blindColumns(p, 640), 23);
        p.range.minDisparity = -16;
        QCOMPARE(SadBlockMatcher::blindColumns(p, 640), 7);
        QCOMPARE(SadBlockMatcher::blindColumns(sadParameters(256, 15), 5), 5); // never past the image

        const Scene s = scene(QStringLiteral("teddy"));
        const auto pair = readImagePair(s.left, s.right);
        QVERIFY(pair);
        StereoMatcher matcher(sadParameters(256, 15)); // 256 disparities on a 450 px wide pair
        const auto d = matcher.compute(pair->left, pair->right);
        QVERIFY(d);
        QCOMPARE(d->blindColumns, 7);
        QCOMPARE(cv::countNonZero(d->validMask().colRange(0, 7)), 0);
        QVERIFY(cv::countNonZero(d->validMask().colRange(7, 256)) > 0); // StereoBM: none at all
        // The dispatch hands out our fixed point, 1/16 px.
        const cv::Mat &raw = matcher.fixedPointDisparity();
        QCOMPARE(raw.type(), CV_16S);
        for (int y = 0; y < raw.rows; y += 13)
            for (int x = 0; x < raw.cols; x += 17)
                if (raw.at<short>(y, x) >= 0)
                    QCOMPARE(d->pixels(y, x), float(raw.at<short>(y, x)) / 16.0f);
    }

    void rejectedParameters_data()
    {
        QTest::addColumn<QString>("field");
        QTest::addColumn<int>("value");
        QTest::addColumn<QString>("message");
        QTest::newRow("block of 3") << "blockSize" << 3 << "--block-size: 3 is too small for block matching";
        QTest::newRow("even block") << "blockSize" << 8 << "--block-size: 8 is not allowed for block matching";
        QTest::newRow("no disparities") << "numDisparities" << 0 << "--num-disparities: 0 is not allowed";
        QTest::newRow("even pre-filter size") << "preFilterSize" << 6 << "--pre-filter-size: 6 is not allowed";
        QTest::newRow("pre-filter cap 0") << "preFilterCap" << 0 << "--pre-filter-cap: 0 is out of range; allowed: 1 to 63";
        QTest::newRow("pre-filter cap 64") << "preFilterCap" << 64 << "--pre-filter-cap: 64 is out of range";
        QTest::newRow("negative texture") << "textureThreshold" << -1 << "--texture-threshold: -1 is out of range";
        QTest::newRow("negative uniqueness") << "uniquenessRatio" << -5 << "--uniqueness-ratio: -5 is out of range";
        QTest::newRow("negative speckle window") << "speckleWindowSize" << -1 << "--speckle-window-size: -1";
    }

    void rejectedParameters()
    {
        QFETCH(QString, field);
        QFETCH(int, value);
        QFETCH(QString, message);
        MatcherParameters p = sadParameters(64, 9);
        int *target = field == QLatin1String("blockSize")           ? &p.blockSize
                      : field == QLatin1String("numDisparities")    ? &p.range.numDisparities
                      : field == QLatin1String("preFilterSize")     ? &p.preFilterSize
                      : field == QLatin1String("preFilterCap")      ? &p.preFilterCap
                      : field == QLatin1String("textureThreshold")  ? &p.textureThreshold
                      : field == QLatin1String("uniquenessRatio")   ? &p.uniquenessRatio
                                                                    : &p.speckleWindowSize;
        *target = value;
        SadBlockMatcher matcher(sadParameters(64, 9));
        const auto result = matcher.setParameters(p);
        QVERIFY(!result);
        QVERIFY2(QString::fromStdString(result.error()).contains(message), result.error().c_str());
        QVERIFY(matcher.parameters() == sadParameters(64, 9)); // the previous parameters stay

        // Through StereoMatcher (--matcher sad) the same rule and message.
        StereoMatcher stereo;
        const auto viaStereo = stereo.setParameters(p);
        QVERIFY(!viaStereo);
        QVERIFY2(QString::fromStdString(viaStereo.error()).contains(message), viaStereo.error().c_str());
    }

    void matcherNameAndInputErrors()
    {
        QCOMPARE(toString(MatcherKind::Sad), std::string_view("sad"));
        QVERIFY(matcherKindFromString("sad") == MatcherKind::Sad);
        SadBlockMatcher matcher;
        const auto mismatched = matcher.compute(cv::Mat1b(480, 640, uchar(0)), cv::Mat1b(240, 320, uchar(0)));
        QVERIFY(!mismatched);
        QVERIFY(QString::fromStdString(mismatched.error()).contains(QLatin1String("left is 640x480 and right is 320x240")));
        const auto tiny = matcher.compute(cv::Mat1b(10, 10, uchar(0)), cv::Mat1b(10, 10, uchar(0)));
        QVERIFY(!tiny);
        QVERIFY(QString::fromStdString(tiny.error()).contains(QLatin1String("--block-size: 15 is larger than the 10x10")));
        // Colour input is matched on grey, as StereoBM.
        const Pair pair = planeAt(20, 160, 48, 3);
        cv::Mat leftColour, rightColour;
        cv::cvtColor(pair.left, leftColour, cv::COLOR_GRAY2BGR);
        cv::cvtColor(pair.right, rightColour, cv::COLOR_GRAY2BGR);
        QVERIFY(matcher.compute(leftColour, rightColour));
        const cv::Mat fromColour = matcher.fixedPointDisparity().clone();
        QVERIFY(matcher.compute(pair.left, pair.right));
        QCOMPARE(cv::countNonZero(fromColour != matcher.fixedPointDisparity()), 0);
    }
};

QTEST_APPLESS_MAIN(TestSadBlockMatcher)
#include "tst_sadblockmatcher.moc"
