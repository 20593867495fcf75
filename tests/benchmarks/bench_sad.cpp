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

void speed(const std::vector<ImagePair> &scenes)
{
    std::printf("\nspeed: 5 rectified Bumblebee2 pairs, 256 disparities, block 15, %d threads, median ms per frame "
                "over 60 frames (the two matchers alternate on each frame)\n",
                cv::getNumThreads());
    std::printf("%-10s %10s %10s %9s %12s %9s\n", "size", "StereoBM", "sad", "BM/sad", "sad scalar", "simd x");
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
        SadBlockMatcher sad(p);
        cv::Mat out;
        for (const ImagePair &f : frames) { // warm-up: buffers allocated, caches and threads up
            bm->compute(f.left, f.right, out);
            (void)sad.compute(f.left, f.right);
        }
        std::vector<double> tBm, tSad, tScalar;
        for (int i = 0; i < 60; ++i) {
            const ImagePair &f = frames[static_cast<std::size_t>(i) % frames.size()];
            auto start = Clock::now();
            bm->compute(f.left, f.right, out);
            tBm.push_back(millisecondsSince(start));
            start = Clock::now();
            (void)sad.compute(f.left, f.right);
            tSad.push_back(millisecondsSince(start));
        }
        sad.setUseSimd(false);
        for (int i = 0; i < 5; ++i) {
            const auto start = Clock::now();
            (void)sad.compute(frames[static_cast<std::size_t>(i)].left, frames[static_cast<std::size_t>(i)].right);
            tScalar.push_back(millisecondsSince(start));
        }
        const double a = median(tBm), b = median(tSad), c = median(tScalar);
        std::printf("%4dx%-5d %10.2f %10.2f %8.2fx %12.2f %8.2fx\n", size.width, size.height, a, b, a / b, c, c / b);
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
