// How close the decisions on a matcher's map come to the decisions on ground truth, for each
// matcher and each fill of SPEC 4d. Prints figures; asserts nothing.
//
// Real pairs (the Middlebury pairs in the repository, KITTI #70 from the shared data when it is
// there): T at the 30, 50, 70 and 90 % quantiles of the ground truth's known disparities, r 0.2,
// policy zero, the known-share guard at its default, window statistics over the ground truth's
// known pixels only, on the map the decisions used. Simulated courses whose surfaces are all
// textured: the default decision settings on every frame of a drive toward the goal, against the
// decisions on the frame's exact map. Agreement counts the three methods' outcomes; the fraction
// error is the mean of |fraction above T - the ground truth's| over windows.
#include "BenchmarkTiming.h"
#include "GroundTruthScenes.h"
#include "core/decision/Decision.h"
#include "core/decision/DecisionFill.h"
#include "core/disparity/DisparityReader.h"
#include "core/io/ImagePairReader.h"
#include "core/sim/BundledCourses.h"
#include "core/sim/CourseRenderer.h"
#include "core/stereo/StereoMatcher.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

using namespace stereoavoid;

namespace {

constexpr double kQuantiles[] = {0.30, 0.50, 0.70, 0.90};
constexpr double kRate = 0.20;
constexpr int kTimingRuns = 7;

struct Option {
    std::string name;
    FillParameters fill;
};

std::vector<Option> options()
{
    std::vector<Option> list{{"off", {FillMode::Off, 0}}};
    for (FillMode mode : {FillMode::Near, FillMode::Far})
        for (int run : {16, 32, 64, 128, 100000})
            list.push_back({std::string(toString(mode)) + (run < 100000 ? " " + std::to_string(run) : " any"), {mode, run}});
    return list;
}

const char *matcherName(MatcherKind kind)
{
    return kind == MatcherKind::Sad ? "sad" : kind == MatcherKind::BlockMatching ? "bm" : "sgbm";
}

struct Tally {
    int agree = 0, decisions = 0;
    double fractionError = 0.0;
    int windows = 0;

    void add(const Tally &o)
    {
        agree += o.agree;
        decisions += o.decisions;
        fractionError += o.fractionError;
        windows += o.windows;
    }
    double agreement() const { return decisions > 0 ? double(agree) / decisions : 0.0; }
    double meanError() const { return windows > 0 ? fractionError / windows : 0.0; }
};

void compare(const std::array<WindowSummary, kWindowCount> &estimate, const std::array<WindowSummary, kWindowCount> &truth,
             Tally &tally)
{
    const Decisions a = decide(estimate, kRate), b = decide(truth, kRate);
    tally.agree += (a.mean == b.mean) + (a.threshold == b.threshold) + (a.multi == b.multi);
    tally.decisions += 3;
    for (int k = 0; k < kWindowCount; ++k) {
        tally.fractionError += std::abs(estimate[k].fraction - truth[k].fraction);
        ++tally.windows;
    }
}

// Section 3's statistics with policy zero over the pixels where `truth` is known; the known share
// over the same pixels, from the raw map.
std::array<WindowSummary, kWindowCount> maskedSummaries(const DisparityMap &used, const DisparityMap &raw,
                                                        const DisparityMap &truth, double threshold, double minKnown)
{
    const auto columns = windowColumns(used.width());
    std::array<WindowSummary, kWindowCount> out{};
    for (int k = 0; k < kWindowCount; ++k) {
        std::int64_t n = 0, above = 0, matched = 0;
        double sum = 0.0;
        for (int y = 0; y < used.height(); ++y) {
            const float *u = used.pixels.ptr<float>(y), *r = raw.pixels.ptr<float>(y), *t = truth.pixels.ptr<float>(y);
            for (int x = columns[k].x; x < columns[k].x + columns[k].width; ++x) {
                if (std::isnan(t[x]))
                    continue;
                ++n;
                const bool blind = x < used.blindColumns;
                matched += !blind && !std::isnan(r[x]);
                if (!blind && !std::isnan(u[x])) {
                    sum += u[x];
                    above += u[x] > threshold;
                }
            }
        }
        WindowSummary &s = out[k];
        s.mean = n > 0 ? sum / double(n) : 0.0;
        s.fraction = n > 0 ? double(above) / double(n) : 0.0;
        s.above = above;
        s.known = n > 0 ? double(matched) / double(n) : 1.0;
        s.unknown = s.known < minKnown;
    }
    return out;
}

double quantileOf(const DisparityMap &truth, double q)
{
    std::vector<float> known;
    for (int y = 0; y < truth.height(); ++y)
        for (int x = 0; x < truth.width(); ++x)
            if (const float v = truth.pixels(y, x); !std::isnan(v))
                known.push_back(v);
    std::sort(known.begin(), known.end());
    return known.empty() ? 0.0 : double(known[std::size_t(q * double(known.size() - 1))]);
}

// The poses of a drive from the start toward the goal in steps of 0.2 m, each looking toward the
// goal and 30 degrees to either side, while the robot stays clear of every object.
std::vector<Pose2> drive(const Course &course)
{
    std::vector<Pose2> poses;
    const double dx = course.goal.x - course.start.x, dy = course.goal.y - course.start.y;
    const double length = std::hypot(dx, dy);
    const double heading = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
    for (double s = 0.0; s < length; s += 0.2) {
        const double x = course.start.x + dx * s / length, y = course.start.y + dy * s / length;
        if (overlappingObject(course, x, y, course.robot.radiusM))
            break;
        for (double turn : {-30.0, 0.0, 30.0})
            poses.push_back({x, y, heading + turn});
    }
    return poses;
}

bool allTextured(const Course &course)
{
    if (course.floorTexture == SurfaceTexture::Plain)
        return false;
    return std::none_of(course.objects.begin(), course.objects.end(),
                        [](const CourseObject &o) { return o.texture == SurfaceTexture::Plain; });
}

DisparityMap truthOf(const RenderedFrame &frame)
{
    DisparityMap map;
    map.pixels = frame.disparity.clone();
    return map;
}

void printRow(const char *what, const char *matcher, const std::string &option, const Tally &t)
{
    std::printf("%-10s %-5s %-9s %6d/%-4d %7.3f %9.3f\n", what, matcher, option.c_str(), t.agree, t.decisions,
                t.agreement(), t.meanError());
}

} // namespace

int main()
{
    const std::string root = STEREOAVOID_SOURCE_DIR;
    const std::string shared = root + "/../shared/data";
    std::printf("bench_fidelity on \"%s\"\n", cpuModel().c_str());
    const std::vector<Option> fills = options();
    const MatcherKind matchers[] = {MatcherKind::Sad, MatcherKind::BlockMatching, MatcherKind::SemiGlobal};

    // Real pairs.
    const std::vector<GroundTruthScene> scenes = groundTruthScenes(root, shared);
    std::printf("\nreal pairs: T at the 30/50/70/90 %% quantiles of the ground truth, r 0.2, zero, min-known 0.25\n");
    std::printf("%-10s %-5s %-9s %11s %7s %9s\n", "pair", "match", "fill", "agree", "share", "frac err");
    std::vector<std::vector<Tally>> pairTotals(std::size(matchers), std::vector<Tally>(fills.size()));
    std::vector<double> fillMs, matchMs;
    for (const GroundTruthScene &scene : scenes) {
        const auto pair = readImagePair(scene.left, scene.right);
        const auto truth = readDisparityMap(scene.truth, DisparityEncoding{scene.divisor, 0.0});
        if (!pair || !truth) {
            std::printf("%s: %s\n", scene.name, !pair ? pair.error().c_str() : truth.error().c_str());
            continue;
        }
        for (std::size_t m = 0; m < std::size(matchers); ++m) {
            MatcherParameters p = MatcherParameters::defaultsFor(matchers[m]);
            p.range.numDisparities = scene.numDisparities;
            StereoMatcher matcher(p);
            const auto raw = matcher.compute(pair->left, pair->right);
            if (!raw) {
                std::printf("%s %s: %s\n", scene.name, matcherName(matchers[m]), raw.error().c_str());
                continue;
            }
            for (std::size_t f = 0; f < fills.size(); ++f) {
                DisparityMap used;
                fillForDecision(*raw, fills[f].fill, used);
                Tally tally;
                for (double q : kQuantiles) {
                    const double t = quantileOf(*truth, q);
                    compare(maskedSummaries(used, *raw, *truth, t, DecisionParameters{}.minKnown),
                            maskedSummaries(*truth, *truth, *truth, t, 0.0), tally);
                }
                pairTotals[m][f].add(tally);
                printRow(scene.name, matcherName(matchers[m]), fills[f].name, tally);
            }
        }
    }
    std::printf("\nall pairs\n");
    for (std::size_t m = 0; m < std::size(matchers); ++m)
        for (std::size_t f = 0; f < fills.size(); ++f)
            printRow("all", matcherName(matchers[m]), fills[f].name, pairTotals[m][f]);

    // Simulated courses.
    std::printf("\nsimulated courses (all surfaces textured): default decisions on every frame vs its exact map\n");
    std::printf("%-10s %-5s %-9s %11s %7s %9s\n", "course", "match", "fill", "agree", "share", "frac err");
    std::vector<std::vector<Tally>> simTotals(std::size(matchers), std::vector<Tally>(fills.size()));
    for (const std::string &name : bundledCourseNames()) {
        const auto course = loadCourse(name);
        if (!course || !allTextured(*course))
            continue;
        const CourseRenderer renderer(*course);
        const std::vector<Pose2> poses = drive(*course);
        std::vector<RenderedFrame> frames;
        for (const Pose2 &pose : poses)
            frames.push_back(renderer.render(pose));
        for (std::size_t m = 0; m < std::size(matchers); ++m) {
            StereoMatcher matcher(MatcherParameters::defaultsFor(matchers[m]));
            DecisionParameters decision;
            decision.maxDisparity = matcher.parameters().range.maxDisparity();
            std::vector<DisparityMap> raws;
            for (const RenderedFrame &frame : frames) {
                const auto start = std::chrono::steady_clock::now();
                raws.push_back(*matcher.compute(frame.left, frame.right));
                if (matchers[m] == MatcherKind::Sad)
                    matchMs.push_back(millisecondsSince(start));
            }
            for (std::size_t f = 0; f < fills.size(); ++f) {
                Tally tally;
                for (std::size_t i = 0; i < frames.size(); ++i) {
                    DisparityMap used;
                    const auto start = std::chrono::steady_clock::now();
                    fillForDecision(raws[i], fills[f].fill, used);
                    if (matchers[m] == MatcherKind::Sad && fills[f].fill == FillParameters{})
                        fillMs.push_back(millisecondsSince(start));
                    const FrameDecision estimate = evaluate(
                        computeWindowStats(used, decision.threshold, decision.band, {}, &raws[i]), decision);
                    const FrameDecision truth = evaluate(truthOf(frames[i]), decision);
                    compare(estimate.summaries, truth.summaries, tally);
                }
                simTotals[m][f].add(tally);
                printRow(name.c_str(), matcherName(matchers[m]), fills[f].name, tally);
            }
        }
    }
    std::printf("\nall courses\n");
    for (std::size_t m = 0; m < std::size(matchers); ++m)
        for (std::size_t f = 0; f < fills.size(); ++f)
            printRow("all", matcherName(matchers[m]), fills[f].name, simTotals[m][f]);

    if (matchMs.size() >= std::size_t(kTimingRuns) && fillMs.size() >= std::size_t(kTimingRuns)) {
        const Spread match = spreadOf(matchMs), fill = spreadOf(fillMs);
        std::printf("\ntime per 640x480 course frame: sad %s ms, fill (near, default run) %s ms: %.1f %% of the match\n",
                    formatSpread(match).c_str(), formatSpread(fill, 3).c_str(), 100.0 * fill.median / match.median);
    }
    return 0;
}
