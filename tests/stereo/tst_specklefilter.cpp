// SpeckleFilter: the same map as cv::filterSpeckles on random maps of every shape, on a matched
// Bumblebee2 frame, and for regions that cross the bands it labels on separate threads.
#include "core/io/ImagePairReader.h"
#include "core/stereo/SpeckleFilter.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <opencv2/calib3d.hpp>

#include <QTest>

using namespace stereoavoid;

namespace {

constexpr short kInvalid = -16;

cv::Mat openCvFiltered(const cv::Mat &map, int maxSize, int maxDiff)
{
    cv::Mat out = map.clone();
    cv::filterSpeckles(out, kInvalid, maxSize, maxDiff);
    return out;
}

cv::Mat ourFiltered(SpeckleFilter &filter, const cv::Mat &map, int maxSize, int maxDiff)
{
    cv::Mat out = map.clone();
    filter.apply(out, kInvalid, maxSize, maxDiff);
    return out;
}

int differences(const cv::Mat &a, const cv::Mat &b) { return cv::countNonZero(a != b); }

} // namespace

class TestSpeckleFilter : public QObject
{
    Q_OBJECT

private slots:
    // Maps of few levels (so regions touch and merge), with holes, from one row or column to more
    // rows than bands; one filter object for all, so its kept buffers are exercised too.
    void equalsOpenCvOnRandomMaps()
    {
        cv::RNG rng(20261217);
        SpeckleFilter filter;
        int changed = 0;
        for (int trial = 0; trial < 400; ++trial) {
            const int rows = trial < 20 ? 1 : rng.uniform(1, 130), cols = trial >= 20 && trial < 40 ? 1 : rng.uniform(1, 90);
            const int levels = rng.uniform(1, 7), holePercent = rng.uniform(0, 60);
            cv::Mat map(rows, cols, CV_16S);
            for (int y = 0; y < rows; ++y) {
                for (int x = 0; x < cols; ++x)
                    map.at<short>(y, x) = rng.uniform(0, 100) < holePercent ? kInvalid : short(rng.uniform(0, levels) * 10);
            }
            const int maxSize = rng.uniform(0, 60), maxDiff = rng.uniform(0, 25);
            const cv::Mat expected = openCvFiltered(map, maxSize, maxDiff);
            const cv::Mat ours = ourFiltered(filter, map, maxSize, maxDiff);
            if (differences(expected, map) > 0)
                ++changed;
            QVERIFY2(differences(expected, ours) == 0,
                     qPrintable(QStringLiteral("trial %1: %2x%3, size %4, diff %5").arg(trial).arg(cols).arg(rows).arg(maxSize).arg(maxDiff)));
        }
        QVERIFY(changed > 200); // most trials do remove speckles, so equality says something
    }

    // A region that winds down through every band, smaller than the size limit in each: one
    // region of 480 pixels, kept; the same shape cut in two at one row is two regions of about
    // 240, both removed.
    void regionsAcrossBandsAreJoined()
    {
        const int rows = 240, cols = 40, maxSize = 300;
        cv::Mat map(rows, cols, CV_16S, cv::Scalar::all(kInvalid));
        for (int y = 0; y < rows; ++y) // two pixels wide, one step aside every 30 rows
            map(cv::Rect((y / 30) % 2 == 0 ? 5 : 6, y, 2, 1)).setTo(cv::Scalar::all(100));
        SpeckleFilter filter;
        const cv::Mat kept = ourFiltered(filter, map, maxSize, 0);
        QCOMPARE(differences(kept, map), 0);
        QCOMPARE(differences(kept, openCvFiltered(map, maxSize, 0)), 0);

        map.row(rows / 2).setTo(cv::Scalar::all(kInvalid));
        const cv::Mat cut = ourFiltered(filter, map, maxSize, 0);
        QCOMPARE(cv::countNonZero(cut != kInvalid), 0);
        QCOMPARE(differences(cut, openCvFiltered(map, maxSize, 0)), 0);
    }

    // Neighbours differing by more than the range are apart: a 2x2 block beside a large flat
    // region is removed at range 4 and kept (joined) at range 5.
    void theRangeSeparatesRegions()
    {
        cv::Mat map(20, 20, CV_16S, cv::Scalar::all(50));
        map(cv::Rect(8, 8, 2, 2)).setTo(cv::Scalar::all(55));
        SpeckleFilter filter;
        const cv::Mat apart = ourFiltered(filter, map, 10, 4);
        QCOMPARE(cv::countNonZero(apart == kInvalid), 4);
        QCOMPARE(differences(ourFiltered(filter, map, 10, 5), map), 0);
    }

    // What the SAD matcher gives on a real frame, speckles and all.
    void equalsOpenCvOnAMatchedFrame()
    {
        const std::string dir = STEREOAVOID_TESTS_DATA "/middlebury-teddy/";
        const auto pair = readImagePair(dir + "im2.png", dir + "im6.png");
        QVERIFY2(pair, pair ? "" : pair.error().c_str());
        MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
        p.range.numDisparities = 64;
        p.speckleWindowSize = 0;
        SadBlockMatcher matcher(p);
        QVERIFY(matcher.compute(pair->left, pair->right));
        const cv::Mat raw = matcher.fixedPointDisparity().clone();
        const short invalid = static_cast<short>((p.range.minDisparity - 1) * 16);
        SpeckleFilter filter;
        for (const auto &[maxSize, maxDiff] : {std::pair{100, 32}, std::pair{400, 16}, std::pair{50, 0}}) {
            cv::Mat expected = raw.clone(), ours = raw.clone();
            cv::filterSpeckles(expected, invalid, maxSize, maxDiff);
            filter.apply(ours, invalid, maxSize, maxDiff);
            QVERIFY(differences(expected, raw) > 500); // 701, 1549 and 88221 pixels
            QCOMPARE(differences(expected, ours), 0);
        }
    }
};

QTEST_APPLESS_MAIN(TestSpeckleFilter)
#include "tst_specklefilter.moc"
