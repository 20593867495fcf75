// The stereo module on real data: speed of rectify + match beside a bare cv::StereoBM::compute on
// the same frames, bad-pixel rates against ground truth, and the Bumblebee2 scenes from raw
// images to decisions. Prints figures and ratios; asserts nothing.
#include "BareStereoBM.h"
#include "BenchmarkTiming.h"
#include "GroundTruthScenes.h"
#include "core/calibration/CalibrationReader.h"
#include "core/decision/Decision.h"
#include "core/disparity/DisparityReader.h"
#include "core/disparity/DisparityScore.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/StereoProcessor.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

using namespace stereoavoid;

namespace {

// The same camera at another resolution: intrinsics scale with the image.
StereoCalibration scaled(const StereoCalibration &c, ImageSize size)
{
    StereoCalibration s = c;
    const double fx = double(size.width) / c.imageSize.width, fy = double(size.height) / c.imageSize.height;
    for (Eigen::Matrix3d *k : {&s.K1, &s.K2}) {
        k->row(0) *= fx;
        k->row(1) *= fy;
    }
    s.imageSize = size;
    s.computeRectification();
    return s;
}

void speed(const std::string &root)
{
    const std::string pairs = root + "/resources/samples/bumblebee2/";
    auto calibration = readCalibration(pairs + "stereo.yaml");
    if (!calibration) {
        std::printf("speed: %s\n", calibration.error().c_str());
        return;
    }
    std::vector<ImagePair> frames;
    for (const char *name : {"chair01", "garden01", "lantern01", "stones01", "wall01"}) {
        auto pair = readImagePair(pairs + name + "_left.jpg", pairs + name + "_right.jpg");
        if (pair)
            frames.push_back(std::move(*pair));
    }
    std::printf("\nspeed: 5 raw Bumblebee2 pairs, 256 disparities, block 15, median ms per frame over 80 frames\n");
    std::printf("%-10s %9s %9s %9s %12s %9s\n", "size", "rectify", "match", "module", "bare BM", "overhead");
    for (const ImageSize size : {ImageSize{640, 480}, ImageSize{1024, 768}}) {
        std::vector<ImagePair> sized;
        for (const ImagePair &f : frames) {
            ImagePair s;
            cv::resize(f.left, s.left, cv::Size(size.width, size.height), 0, 0, cv::INTER_LINEAR);
            cv::resize(f.right, s.right, cv::Size(size.width, size.height), 0, 0, cv::INTER_LINEAR);
            sized.push_back(std::move(s));
        }
        StereoProcessor processor;
        processor.setCalibration(scaled(*calibration, size));
        // Bare OpenCV with the same parameters, on the module's own rectified grey frames; the two
        // run alternately on each frame so that load on the machine falls on both alike.
        const MatcherParameters &p = processor.matcherParameters();
        auto bm = makeBareStereoBM(p);
        std::vector<double> rectify, match, module, bare;
        cv::Mat out;
        for (int i = 0; i < 80; ++i) {
            const ImagePair &f = sized[static_cast<std::size_t>(i) % sized.size()];
            auto start = Clock::now();
            auto frame = processor.process(f.left, f.right);
            module.push_back(millisecondsSince(start));
            rectify.push_back(frame->rectifyMs);
            match.push_back(frame->matchMs);
            const cv::Mat l = frame->rectifiedLeft.clone(), r = frame->rectifiedRight.clone();
            start = Clock::now();
            bm->compute(l, r, out);
            bare.push_back(millisecondsSince(start));
        }
        const double total = median(module), reference = median(bare);
        std::printf("%4dx%-5d %9.2f %9.2f %9.2f %12.2f %8.1f%%\n", size.width, size.height, median(rectify),
                    median(match), total, reference, 100.0 * (total - reference) / reference);
    }
}

MatcherParameters openCvSample(MatcherKind kind, int numDisparities)
{
    MatcherParameters p = MatcherParameters::defaultsFor(kind);
    p.range.numDisparities = numDisparities;
    p.blockSize = kind == MatcherKind::BlockMatching ? 9 : 3;
    return p;
}

void accuracy(const std::string &root, const std::string &shared)
{
    const std::vector<GroundTruthScene> scenes = groundTruthScenes(root, shared);

    std::printf("\naccuracy: bad-pixel rate (|d - gt| > 1 px or no estimate; 10 px border out)\n");
    std::printf("%-9s %-5s %10s %14s %10s %9s\n", "scene", "match", "defaults", "OpenCV sample", "missing", "rms px");
    for (const GroundTruthScene &scene : scenes) {
        const auto pair = readImagePair(scene.left, scene.right);
        const auto truth = readDisparityMap(scene.truth, DisparityEncoding{scene.divisor, 0.0});
        if (!pair || !truth)
            continue;
        for (MatcherKind kind : {MatcherKind::BlockMatching, MatcherKind::SemiGlobal}) {
            MatcherParameters ours = MatcherParameters::defaultsFor(kind);
            ours.range.numDisparities = scene.numDisparities;
            StereoMatcher a(ours), b(openCvSample(kind, scene.numDisparities));
            const DisparityScore sa = scoreDisparity(*a.compute(pair->left, pair->right), *truth);
            const DisparityScore sb = scoreDisparity(*b.compute(pair->left, pair->right), *truth);
            std::printf("%-9s %-5s %10.4f %14.4f %10.4f %9.2f\n", scene.name, kind == MatcherKind::BlockMatching ? "bm" : "sgbm",
                        sa.badRate(), sb.badRate(), sa.missingRate(), sa.rmsError);
        }
    }
}

void bumblebeeScenes(const std::string &root)
{
    const std::string pairs = root + "/resources/samples/bumblebee2/";
    auto calibration = readCalibration(pairs + "stereo.yaml");
    if (!calibration)
        return;
    std::printf("\nBumblebee2 scenes, raw -> rectified -> matched (256 disparities) -> decided (T 120, r 0.2, zero)\n");
    std::printf("%-10s %-5s %8s %8s %8s %8s %-10s %-10s %-10s\n", "scene", "match", "valid", "left", "center", "right", "mean",
                "threshold", "multi");
    for (MatcherKind kind : {MatcherKind::BlockMatching, MatcherKind::SemiGlobal}) {
        StereoProcessor processor;
        processor.setCalibration(*calibration);
        (void)processor.setMatcherParameters(MatcherParameters::defaultsFor(kind));
        for (const char *name : {"chair01", "garden01", "lantern01", "stones01", "wall01"}) {
            auto pair = readImagePair(pairs + name + "_left.jpg", pairs + name + "_right.jpg");
            auto frame = processor.process(pair->left, pair->right);
            const FrameDecision d = evaluate(frame->disparity, DecisionParameters{});
            const auto validOf = [&](int k) { return double(d.stats.windows[k].valid) / double(d.stats.windows[k].pixels); };
            const double all = double(cv::countNonZero(frame->disparity.validMask())) / double(frame->disparity.pixels.total());
            std::printf("%-10s %-5s %7.1f%% %7.1f%% %7.1f%% %7.1f%% %-10s %-10s %-10s\n", name,
                        kind == MatcherKind::BlockMatching ? "bm" : "sgbm", 100 * all, 100 * validOf(0), 100 * validOf(1),
                        100 * validOf(2), toString(d.decisions.mean).data(), toString(d.decisions.threshold).data(),
                        toString(d.decisions.multi).data());
        }
    }
}

} // namespace

int main()
{
    const std::string root = STEREOAVOID_SOURCE_DIR;
    const std::string shared = root + "/../shared/data";
    accuracy(root, shared);
    bumblebeeScenes(root);
    speed(root);
    return 0;
}
