// The stereo module on real data: speed of rectify + match beside the bare matcher (ours and
// cv::StereoBM) on the same frames, --downscale's rate and decision agreement, bad-pixel rates
// against ground truth, and the Bumblebee2 scenes from raw images to decisions. Prints figures and
// ratios; asserts nothing.
#include "BareStereoBM.h"
#include "BenchmarkTiming.h"
#include "GroundTruthScenes.h"
#include "core/calibration/CalibrationReader.h"
#include "core/decision/Decision.h"
#include "core/disparity/DisparityReader.h"
#include "core/disparity/DisparityScore.h"
#include "core/io/ImagePairReader.h"
#include "core/settings/ParameterTable.h"
#include "core/stereo/StereoProcessor.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

using namespace stereoavoid;

namespace {

const char *const kScenes[] = {"chair01", "garden01", "lantern01", "stones01", "wall01"};
constexpr int kRuns = 7;

std::vector<ImagePair> bumblebeePairs(const std::string &pairs)
{
    std::vector<ImagePair> frames;
    for (const char *name : kScenes) {
        auto pair = readImagePair(pairs + name + "_left.jpg", pairs + name + "_right.jpg");
        if (pair)
            frames.push_back(std::move(*pair));
    }
    return frames;
}

// The module (grey, one remap, match) beside the bare matcher on the module's own rectified grey
// frames, alternately on each frame so that load on the machine falls on both alike; medians per
// run, and their spread over the runs.
void speed(const std::string &root)
{
    const std::string pairs = root + "/resources/samples/bumblebee2/";
    auto calibration = readCalibration(pairs + "stereo.yaml");
    if (!calibration) {
        std::printf("speed: %s\n", calibration.error().c_str());
        return;
    }
    const std::vector<ImagePair> frames = bumblebeePairs(pairs);
    constexpr int kFramesPerRun = 10;
    std::printf("\nspeed: 5 raw colour Bumblebee2 pairs, 256 disparities, block 15; ms per frame, median [25th-75th "
                "percentile] of the medians of %d runs of %d frames\nCPU: %s\n",
                kRuns, kFramesPerRun, cpuModel().c_str());
    std::printf("%-9s %-5s %-20s %-20s %-20s %-20s %-20s %-18s\n", "size", "match", "rectify", "match", "module", "bare",
                "overhead %", "colour view");
    for (const ImageSize size : {ImageSize{640, 480}, ImageSize{1024, 768}}) {
        std::vector<ImagePair> sized;
        for (const ImagePair &f : frames) {
            ImagePair s;
            cv::resize(f.left, s.left, cv::Size(size.width, size.height), 0, 0, cv::INTER_LINEAR);
            cv::resize(f.right, s.right, cv::Size(size.width, size.height), 0, 0, cv::INTER_LINEAR);
            sized.push_back(std::move(s));
        }
        for (const MatcherKind kind : {MatcherKind::Sad, MatcherKind::BlockMatching}) {
            StereoProcessor processor;
            processor.setCalibration(scaledCalibration(*calibration, calibration->imageSize, size));
            const MatcherParameters p = MatcherParameters::defaultsFor(kind);
            (void)processor.setMatcherParameters(p);
            SadBlockMatcher sad(p);
            auto bm = makeBareStereoBM(p);
            cv::Mat out;
            std::vector<double> rectify, match, module, bare, view;
            for (int run = 0; run < kRuns; ++run) {
                std::vector<double> r, m, all, b, v;
                for (int i = 0; i < kFramesPerRun; ++i) {
                    const ImagePair &f = sized[static_cast<std::size_t>(i) % sized.size()];
                    auto start = Clock::now();
                    auto frame = processor.process(f.left, f.right);
                    all.push_back(millisecondsSince(start));
                    r.push_back(frame->rectifyMs);
                    m.push_back(frame->matchMs);
                    const cv::Mat l = frame->rectifiedLeft.clone(), rr = frame->rectifiedRight.clone();
                    start = Clock::now();
                    if (kind == MatcherKind::Sad)
                        (void)sad.compute(l, rr);
                    else
                        bm->compute(l, rr, out);
                    b.push_back(millisecondsSince(start));
                    start = Clock::now();
                    const cv::Mat shown = frame->view.image();
                    v.push_back(millisecondsSince(start));
                }
                rectify.push_back(median(r));
                match.push_back(median(m));
                module.push_back(median(all));
                bare.push_back(median(b));
                view.push_back(median(v));
            }
            std::vector<double> overhead;
            for (double ratio : ratiosOf(module, bare))
                overhead.push_back(100.0 * (ratio - 1.0));
            std::printf("%4dx%-4d %-5s %-20s %-20s %-20s %-20s %-20s %-18s\n", size.width, size.height,
                        toString(kind).data(), formatSpread(spreadOf(rectify)).c_str(),
                        formatSpread(spreadOf(match)).c_str(), formatSpread(spreadOf(module)).c_str(),
                        formatSpread(spreadOf(bare)).c_str(), formatSpread(spreadOf(overhead), 1).c_str(),
                        formatSpread(spreadOf(view)).c_str());
        }
    }
    std::printf("(module: grey conversion, one remap per image with CV_16SC2 maps built once, the matcher and its "
                "map in pixels; bare: the matcher alone on the same rectified grey images; colour view: the "
                "full-size colour rectification a window asks for, outside the module's time)\n");
}

// --downscale on the five scenes: the module's rate and how often each method decides as at full
// resolution, with the settings the factor gives (T and the search range rescaled, SPEC 2).
void downscale(const std::string &root)
{
    const std::string pairs = root + "/resources/samples/bumblebee2/";
    auto calibration = readCalibration(pairs + "stereo.yaml");
    if (!calibration)
        return;
    const std::vector<ImagePair> frames = bumblebeePairs(pairs);
    std::printf("\ndownscale: the 5 raw Bumblebee2 pairs at 640x480 with stereo.yaml, default matcher (sad) and "
                "decision settings; frames per second of the module, median [25th-75th] over %d runs of the 5 "
                "pairs twice; agreement: scenes where the method decides as at full resolution\nCPU: %s\n",
                kRuns, cpuModel().c_str());
    std::printf("%-6s %-9s %-5s %-5s %-20s %-9s %-9s %-9s  %s\n", "factor", "processed", "T px", "range", "frames/s",
                "mean", "threshold", "multi", "decisions (mean/threshold/multi) per scene");
    std::vector<Decisions> full;
    for (const int factor : {1, 2, 4}) {
        Settings settings;
        if (auto applied = applyParameter(settings, "downscale", std::to_string(factor)); !applied) {
            std::printf("%s\n", applied.error().c_str());
            return;
        }
        StereoProcessor processor;
        processor.setCalibration(*calibration);
        (void)processor.setDownscale(factor);
        (void)processor.setMatcherParameters(settings.matcher);
        std::vector<double> rates;
        for (int run = 0; run < kRuns; ++run) {
            const auto start = Clock::now();
            for (int i = 0; i < 10; ++i) {
                const ImagePair &f = frames[static_cast<std::size_t>(i) % frames.size()];
                (void)processor.process(f.left, f.right);
            }
            rates.push_back(10.0 * 1000.0 / millisecondsSince(start));
        }
        std::vector<Decisions> decided;
        cv::Size processed;
        for (const ImagePair &f : frames) {
            auto frame = processor.process(f.left, f.right);
            processed = frame->disparity.pixels.size();
            decided.push_back(evaluate(frame->disparity, settings.decisionParameters()).decisions);
        }
        if (factor == 1)
            full = decided;
        int agree[3] = {0, 0, 0};
        std::string perScene;
        for (std::size_t i = 0; i < decided.size(); ++i) {
            agree[0] += decided[i].mean == full[i].mean;
            agree[1] += decided[i].threshold == full[i].threshold;
            agree[2] += decided[i].multi == full[i].multi;
            perScene += std::string(i ? ", " : "") + toString(decided[i].mean).data() + "/"
                + toString(decided[i].threshold).data() + "/" + toString(decided[i].multi).data();
        }
        const auto share = [&](int k) { return std::to_string(agree[k]) + "/" + std::to_string(decided.size()); };
        std::printf("1/%-4d %4dx%-4d %-5g %-5d %-20s %-9s %-9s %-9s  %s\n", factor, processed.width, processed.height,
                    settings.decision.threshold, settings.matcher.range.numDisparities,
                    formatSpread(spreadOf(rates), 1).c_str(), share(0).c_str(), share(1).c_str(), share(2).c_str(),
                    perScene.c_str());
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
    downscale(root);
    return 0;
}
