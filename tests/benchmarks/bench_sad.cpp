// SadBlockMatcher beside OpenCV's StereoBM with the same settings: speed on the rectified
// Bumblebee2 scenes at 640x480 and 1024x768 with 256 disparities, bad-pixel rates against ground
// truth with and without StereoBM's blind band, and how much of the left window each fills.
// Prints figures and ratios; asserts nothing.
#include "BareStereoBM.h"
#include "BenchmarkTiming.h"
#include "GroundTruthScenes.h"
#include "core/calibration/CalibrationReader.h"
#include "core/disparity/DisparityReader.h"
#include "core/disparity/DisparityScore.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/Rectifier.h"
#include "core/stereo/sad/SadBlockMatcher.h"
#include "core/stereo/StereoMatcher.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace stereoavoid;

namespace {

const char *const kScenes[] = {"chair01", "garden01", "lantern01", "stones01", "wall01"};

MatcherParameters withKind(MatcherKind kind, int numDisparities, int blockSize)
{
    MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::BlockMatching);
    p.kind = kind;
    p.range.numDisparities = numDisparities;
    p.blockSize = blockSize;
    return p;
}

// The five scenes rectified with their own calibration, in grey.
std::vector<ImagePair> rectifiedScenes(const std::string &root)
{
    const std::string dir = root + "/resources/samples/bumblebee2/";
    std::vector<ImagePair> frames;
    auto calibration = readCalibration(dir + "stereo.yaml");
    if (!calibration) {
        std::printf("calibration: %s\n", calibration.error().c_str());
        return frames;
    }
    Rectifier rectifier;
    rectifier.setCalibration(*calibration);
    for (const char *name : kScenes) {
        auto pair = readImagePair(dir + name + "_left.jpg", dir + name + "_right.jpg");
        if (!pair)
            continue;
        cv::Mat l, r;
        if (!rectifier.rectify(pair->left, pair->right, l, r))
            continue;
        ImagePair grey;
        cv::cvtColor(l, grey.left, cv::COLOR_BGR2GRAY);
        cv::cvtColor(r, grey.right, cv::COLOR_BGR2GRAY);
        frames.push_back(std::move(grey));
    }
    return frames;
}

// The core clock, from a chain of dependent adds (one per cycle on every x86-64 core of the last
// decade); median of 5.
double clockGHz()
{
    std::vector<double> ghz;
    for (int run = 0; run < 5; ++run) {
        const long long n = 200'000'000;
        long long x = 0;
        const auto start = Clock::now();
        for (long long i = 0; i < n; ++i) {
#if defined(__GNUC__) && defined(__x86_64__)
            asm volatile("add $1, %0" : "+r"(x));
#else
            x += i;
#endif
        }
        ghz.push_back(double(n) / (millisecondsSince(start) * 1e6));
    }
    return median(ghz);
}

// StereoBM's evaluations: every searched column (past its blind band) times every disparity.
long long stereoBmEvaluations(const MatcherParameters &p, cv::Size size)
{
    const int half = p.blockSize / 2;
    const int columns = std::max(size.width - half - (p.range.minDisparity + p.range.numDisparities - 1 + half), 0);
    return (long long)columns * p.range.numDisparities * std::max(size.height - 2 * half, 0);
}

void speed(const std::vector<ImagePair> &scenes)
{
    const int threads = cv::getNumThreads();
    const double ghz = clockGHz();
    const int widest = SadBlockMatcher::widestVectorBytes();
    // The machine's limit for this formulation, an estimate: per vector of 16-bit costs, the
    // fewest vector operations a cost needs (two absolute differences of 3 operations each, 2 to
    // widen, 1 subtraction and 1 addition for the column sum, 2 for the block sum, 1 minimum:
    // 10), 4 vector operations per cycle, all cores at the measured clock.
    const auto limit = [&](int vectorBytes) { return threads * ghz * 1e9 * 4.0 * (vectorBytes / 2) / 10.0; };
    std::printf("\nspeed: 5 rectified Bumblebee2 pairs, 256 disparities, block 15, %d threads, CPU %s, clock %.2f GHz "
                "(dependent adds)\nms per frame, median [25th-75th percentile] over 40 frames; StereoBM and ours "
                "alternate on each frame, ratios are per frame\n",
                threads, cpuModel().c_str(), ghz);
    std::printf("%-9s %-20s %-20s %-18s %-20s %-18s %10s\n", "size", "StereoBM", std::to_string(widest).append(" B vectors").c_str(),
                "BM/sad", widest > 32 ? "32 B (no AVX-512)" : "baseline", "BM/sad (32 B)", "scalar");
    const MatcherParameters p = withKind(MatcherKind::Sad, 256, 15);
    for (const cv::Size size : {cv::Size(640, 480), cv::Size(1024, 768)}) {
        std::vector<ImagePair> frames;
        for (const ImagePair &f : scenes) {
            ImagePair s;
            cv::resize(f.left, s.left, size, 0, 0, cv::INTER_LINEAR);
            cv::resize(f.right, s.right, size, 0, 0, cv::INTER_LINEAR);
            frames.push_back(std::move(s));
        }
        auto bm = makeBareStereoBM(p);
        SadBlockMatcher sad(p), narrow(p);
        narrow.setMaxVectorBytes(widest > 32 ? 32 : 16);
        cv::Mat out;
        for (const ImagePair &f : frames) { // warm-up: buffers allocated, caches and threads up
            bm->compute(f.left, f.right, out);
            (void)sad.compute(f.left, f.right);
            (void)narrow.compute(f.left, f.right);
        }
        std::vector<double> tBm, tSad, tNarrow, tScalar;
        for (int i = 0; i < 40; ++i) {
            const ImagePair &f = frames[static_cast<std::size_t>(i) % frames.size()];
            auto start = Clock::now();
            bm->compute(f.left, f.right, out);
            tBm.push_back(millisecondsSince(start));
            start = Clock::now();
            (void)sad.compute(f.left, f.right);
            tSad.push_back(millisecondsSince(start));
            start = Clock::now();
            (void)narrow.compute(f.left, f.right);
            tNarrow.push_back(millisecondsSince(start));
        }
        SadBlockMatcher scalar(p);
        scalar.setUseSimd(false);
        for (int i = 0; i < 5; ++i) {
            const auto start = Clock::now();
            (void)scalar.compute(frames[static_cast<std::size_t>(i)].left, frames[static_cast<std::size_t>(i)].right);
            tScalar.push_back(millisecondsSince(start));
        }
        std::printf("%4dx%-4d %-20s %-20s %-18s %-20s %-18s %10.1f\n", size.width, size.height,
                    formatSpread(spreadOf(tBm)).c_str(), formatSpread(spreadOf(tSad)).c_str(),
                    formatSpread(spreadOf(ratiosOf(tBm, tSad))).c_str(), formatSpread(spreadOf(tNarrow)).c_str(),
                    formatSpread(spreadOf(ratiosOf(tBm, tNarrow))).c_str(), median(tScalar));

        // Evaluations per second, against the estimate of the limit.
        const double ours = double(sad.lastRunEvaluations()), theirs = double(stereoBmEvaluations(p, size));
        const double rateSad = ours / (median(tSad) * 1e-3), rateNarrow = ours / (median(tNarrow) * 1e-3);
        const double rateBm = theirs / (median(tBm) * 1e-3);
        std::printf("          evaluations per frame: ours %.1f M, StereoBM %.1f M (%.2fx); per second: StereoBM %.2f G, "
                    "ours %.2f G (%.0f%% of the %d B limit %.1f G), 32 B %.2f G (%.0f%% of %.1f G)\n",
                    ours * 1e-6, theirs * 1e-6, ours / theirs, rateBm * 1e-9, rateSad * 1e-9,
                    100.0 * rateSad / limit(widest), widest, limit(widest) * 1e-9, rateNarrow * 1e-9,
                    100.0 * rateNarrow / limit(32), limit(32) * 1e-9);
    }
}

void accuracy(const std::string &root, const std::string &shared)
{
    const std::vector<GroundTruthScene> scenes = groundTruthScenes(root, shared);

    std::printf("\naccuracy: bad-pixel rate (|d - gt| > 1 px or no estimate; 10 px border out), block 15 and 9, "
                "otherwise the defaults;\n'whole' scores every column, 'past band' only columns >= min + num "
                "(where StereoBM searches)\n");
    std::printf("%-9s %5s %4s %9s %9s %9s %9s %9s %9s\n", "scene", "block", "num", "BM whole", "sad whole", "BM past",
                "sad past", "BM miss", "sad miss");
    for (const GroundTruthScene &scene : scenes) {
        const auto pair = readImagePair(scene.left, scene.right);
        const auto truth = readDisparityMap(scene.truth, DisparityEncoding{scene.divisor, 0.0});
        if (!pair || !truth) {
            std::printf("%-9s unreadable\n", scene.name);
            continue;
        }
        for (int block : {15, 9}) {
            StereoMatcher bm(withKind(MatcherKind::BlockMatching, scene.numDisparities, block));
            StereoMatcher sad(withKind(MatcherKind::Sad, scene.numDisparities, block));
            const auto dBm = bm.compute(pair->left, pair->right);
            const auto dSad = sad.compute(pair->left, pair->right);
            if (!dBm || !dSad)
                continue;
            const int band = scene.numDisparities;
            const DisparityScore wb = scoreDisparity(*dBm, *truth), ws = scoreDisparity(*dSad, *truth);
            const DisparityScore pb = scoreDisparity(*dBm, *truth, 1.0, 10, band);
            const DisparityScore ps = scoreDisparity(*dSad, *truth, 1.0, 10, band);
            std::printf("%-9s %5d %4d %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n", scene.name, block, scene.numDisparities,
                        wb.badRate(), ws.badRate(), pb.badRate(), ps.badRate(), wb.missingRate(), ws.missingRate());
        }
    }
}

void leftWindow(const std::vector<ImagePair> &scenes)
{
    std::printf("\nleft window (columns [0, 213)) valid fraction, rectified Bumblebee2 640x480, 256 disparities, "
                "block 15\n");
    std::printf("%-10s %9s %9s %12s\n", "scene", "StereoBM", "sad", "sad blind");
    StereoMatcher bm(withKind(MatcherKind::BlockMatching, 256, 15));
    StereoMatcher sad(withKind(MatcherKind::Sad, 256, 15));
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const auto a = bm.compute(scenes[i].left, scenes[i].right);
        const auto b = sad.compute(scenes[i].left, scenes[i].right);
        if (!a || !b)
            continue;
        const int w = a->width() / 3;
        const double n = double(w) * a->height();
        std::printf("%-10s %8.1f%% %8.1f%% %12d\n", kScenes[i],
                    100.0 * cv::countNonZero(a->validMask().colRange(0, w)) / n,
                    100.0 * cv::countNonZero(b->validMask().colRange(0, w)) / n, b->blindColumns);
    }
}

} // namespace

int main()
{
    const std::string root = STEREOAVOID_SOURCE_DIR;
    const std::string shared = root + "/../shared/data";
    const std::vector<ImagePair> scenes = rectifiedScenes(root);
    accuracy(root, shared);
    leftWindow(scenes);
    if (!scenes.empty())
        speed(scenes);
    return 0;
}
