// The floor of SPEC 4b: what labelling it (floorProfile + floorMask) and fitting it (fitGround)
// cost beside the project's SAD matcher at 640x480 and 1024x768, how close the smoothed fit gets
// after 10 frames from wrong starts on simulated courses, and what it finds on real frames: KITTI
// 2012 #70 (calibrated: a mount) and the Karlsruhe urban pair (no calibration: the v-disparity line
// itself). Prints figures; asserts nothing. The real frames are read from the shared data folder
// (never copied into the project) and skipped with a message when it is absent.
#include "BenchmarkTiming.h"
#include "core/decision/GroundFit.h"
#include "core/sim/CourseRenderer.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using namespace stereoavoid;

namespace {

constexpr int kRuns = 11;
constexpr int kFrames = 10; // SPEC 4b: the smoothed estimate after 10 frames
constexpr double kTolerance = 3.0;
const std::string kCourses = STEREOAVOID_TESTS_DATA "/courses/";
const std::string kShared = STEREOAVOID_SHARED_DATA;

struct Spread {
    double median, min, max;
};

Spread spread(const std::vector<double> &t)
{
    return {median(t), *std::min_element(t.begin(), t.end()), *std::max_element(t.begin(), t.end())};
}

FloorGeometry geometryOf(const Course &course)
{
    return floorGeometryOf(courseCalibration(course), {course.camera.width, course.camera.height});
}

// The course at another image size, the focal length scaled with it (the same field of view).
Course scaled(Course course, int width, int height)
{
    course.camera.focalPx *= static_cast<double>(width) / course.camera.width;
    course.camera.width = width;
    course.camera.height = height;
    return course;
}

// A search range (a multiple of 16) that reaches the nearest floor of the course's camera.
int rangeFor(const Course &course)
{
    const double nearest = floorDisparity(geometryOf(course), mountOf(course.camera), course.camera.height - 1);
    return std::max(64, static_cast<int>(std::ceil((nearest + 8.0) / 16.0)) * 16);
}

SadBlockMatcher sadFor(int numDisparities)
{
    MatcherParameters p = MatcherParameters::defaultsFor(MatcherKind::Sad);
    p.range.numDisparities = numDisparities;
    return SadBlockMatcher(p);
}

void timings(const Course &base, int width, int height)
{
    const Course course = scaled(base, width, height);
    const FloorGeometry geometry = geometryOf(course);
    const CameraMount truth = mountOf(course.camera);
    const CameraMount start{truth.heightM * 1.2, truth.pitchDeg + 10.0};
    const int range = rangeFor(course);
    SadBlockMatcher sad = sadFor(range);
    const RenderedFrame frame = CourseRenderer(course).render(course.start);
    auto map = sad.compute(frame.left, frame.right); // warm-up: buffers, caches, threads
    GroundFit fit = fitGround(*map, geometry, start, start, kTolerance);
    std::vector<double> match, label, fitting;
    std::int64_t labelled = 0;
    for (int i = 0; i < kRuns; ++i) {
        auto t = Clock::now();
        map = sad.compute(frame.left, frame.right);
        match.push_back(millisecondsSince(t));
        t = Clock::now();
        const cv::Mat1b mask = floorMask(*map, floorProfile(geometry, truth, map->height(), kTolerance));
        label.push_back(millisecondsSince(t));
        labelled = cv::countNonZero(mask);
        t = Clock::now();
        fit = fitGround(*map, geometry, start, start, kTolerance);
        fitting.push_back(millisecondsSince(t));
    }
    const Spread m = spread(match), l = spread(label), f = spread(fitting);
    std::printf("%4dx%-4d %5.0f %4d %7.2f %6.2f-%-6.2f %6.3f %5.3f-%-5.3f %6.3f %5.3f-%-5.3f %7.3f   %s h %.3f m pitch %.2f, "
                "%d rows, %lld inliers; model: %.1f %% floor\n",
                width, height, course.camera.focalPx, range, m.median, m.min, m.max, l.median, l.min, l.max, f.median,
                f.min, f.max, f.median / m.median, fit.fitted ? "fitted" : "NOT fitted", fit.mount.heightM,
                fit.mount.pitchDeg, fit.rows, static_cast<long long>(fit.inliers),
                100.0 * static_cast<double>(labelled) / static_cast<double>(map->pixels.total()));
}

// The robot driving forward for 10 ticks, the fit smoothed by GroundTracker from each wrong start.
void accuracy(const Course &course)
{
    const FloorGeometry geometry = geometryOf(course);
    const CameraMount truth = mountOf(course.camera);
    const CourseRenderer renderer(course);
    SadBlockMatcher sad = sadFor(rangeFor(course));
    std::vector<DisparityMap> maps;
    for (int i = 0; i < kFrames; ++i) {
        Pose2 pose = course.start;
        pose.x += i * course.robot.speedMps / course.robot.rateHz;
        const RenderedFrame frame = renderer.render(pose);
        maps.push_back(*sad.compute(frame.left, frame.right));
    }
    const double offsets[][2] = {{0.2, 10}, {-0.2, -10}, {0.2, -10}, {-0.2, 10}, {0.4, 0}, {0, 14}};
    for (const auto &o : offsets) {
        const CameraMount given{truth.heightM * (1 + o[0]), truth.pitchDeg + o[1]};
        GroundTracker tracker;
        int fitted = 0;
        double worstH = 0, worstP = 0;
        CameraMount used = given;
        for (const DisparityMap &map : maps) {
            const GroundFit fit = fitGround(map, geometry, tracker.estimate().value_or(given), given, kTolerance);
            fitted += fit.fitted ? 1 : 0;
            if (fit.fitted) {
                worstH = std::max(worstH, std::abs(fit.mount.heightM / truth.heightM - 1));
                worstP = std::max(worstP, std::abs(fit.mount.pitchDeg - truth.pitchDeg));
            }
            used = tracker.update(fit, given);
        }
        std::printf("%-22s %4dx%-4d start %+4.0f %% %+4.0f deg: %2d/%d fitted, smoothed h %.4f m (%+.2f %%), pitch %.3f "
                    "(%+.3f deg); worst single fit %.2f %%, %.3f deg\n",
                    course.name.c_str(), course.camera.width, course.camera.height, 100 * o[0], o[1], fitted, kFrames,
                    used.heightM, 100 * (used.heightM / truth.heightM - 1), used.pitchDeg, used.pitchDeg - truth.pitchDeg,
                    100 * worstH, worstP);
    }
}

// KITTI's calibration file: "P0: 12 numbers" etc.
std::vector<double> projection(const std::string &file, const std::string &name)
{
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(name + ":", 0) == 0) {
            std::istringstream values(line.substr(name.size() + 1));
            std::vector<double> p;
            for (double v = 0; values >> v;)
                p.push_back(v);
            if (p.size() == 12)
                return p;
        }
    }
    return {};
}

void report(const char *what, const GroundFit &fit, double ms)
{
    std::printf("  %-34s %s: h %.3f m, pitch %+.2f deg; %d rows, %lld inliers; %.2f ms\n", what,
                fit.fitted ? "fitted" : "NOT fitted (given)", fit.mount.heightM, fit.mount.pitchDeg, fit.rows,
                static_cast<long long>(fit.inliers), ms);
}

GroundFit timedFit(const DisparityMap &map, const FloorGeometry &g, const CameraMount &given,
                   const GroundFitBounds &bounds, double &ms)
{
    GroundFit fit = fitGround(map, g, given, given, kTolerance, bounds); // warm-up
    std::vector<double> t;
    for (int i = 0; i < kRuns; ++i) {
        const auto start = Clock::now();
        fit = fitGround(map, g, given, given, kTolerance, bounds);
        t.push_back(millisecondsSince(start));
    }
    ms = median(t);
    return fit;
}

void kitti()
{
    const std::string dir = kShared + "/kitti/stereo2012_training_000070/";
    if (!std::filesystem::exists(dir)) {
        std::printf("KITTI 2012 #70: not found at %s, skipped\n", dir.c_str());
        return;
    }
    const std::vector<double> p0 = projection(dir + "calib/000070.txt", "P0"),
                              p1 = projection(dir + "calib/000070.txt", "P1");
    if (p0.empty() || p1.empty()) {
        std::printf("KITTI 2012 #70: no P0/P1 in calib/000070.txt, skipped\n");
        return;
    }
    const FloorGeometry g{p0[0], -p1[3] / p1[0], p0[6]};
    const CameraMount given{1.65, 0.0}; // KITTI's camera height; pitch assumed level
    std::printf("KITTI 2012 #70 (f %.3f px, B %.4f m, cy %.2f; given h %.2f m, pitch %.0f; default bounds):\n",
                g.focalPx, g.baselineM, g.cy, given.heightM, given.pitchDeg);
    double ms = 0;
    const cv::Mat truth16 = cv::imread(dir + "disp_occ/000070_10.png", cv::IMREAD_ANYDEPTH);
    if (!truth16.empty()) {
        DisparityMap truth;
        truth16.convertTo(truth.pixels, CV_32F, 1.0 / 256.0);
        truth.pixels.setTo(std::numeric_limits<float>::quiet_NaN(), truth16 == 0); // 0: unknown
        const GroundFit fit = timedFit(truth, g, given, {}, ms);
        report("ground truth (disp_occ, sparse)", fit, ms);
    }
    const cv::Mat left = cv::imread(dir + "image_0/000070_10.png", cv::IMREAD_GRAYSCALE),
                  right = cv::imread(dir + "image_1/000070_10.png", cv::IMREAD_GRAYSCALE);
    for (int range : {128, 192, 256}) {
        SadBlockMatcher sad = sadFor(range);
        const auto map = sad.compute(left, right);
        if (!map) {
            std::printf("  SAD %d: %s\n", range, map.error().c_str());
            continue;
        }
        const GroundFit fit = timedFit(*map, g, given, {}, ms);
        const std::string what = "SAD, " + std::to_string(range) + " disparities, block 15";
        report(what.c_str(), fit, ms);
    }
}

// No calibration: the fit runs on a nominal camera (any f and B: every line d = a (v - cy) + b with
// a > 0 is the floor of some mount of it) and the line is printed in pixels.
void karlsruhe()
{
    const std::string dir = kShared + "/karlsruhe_urban_libelas/";
    if (!std::filesystem::exists(dir)) {
        std::printf("Karlsruhe urban: not found at %s, skipped\n", dir.c_str());
        return;
    }
    std::printf("Karlsruhe urban (no calibration; the line d = a (v - cy) + b, cy = H/2, searched with a nominal f "
                "700 px, B 0.5 m, h 1.65 m x/ 2, pitch 0 +- 20):\n");
    for (const char *name : {"urban1", "urban2"}) {
        const cv::Mat left = cv::imread(dir + name + "_left.pgm", cv::IMREAD_GRAYSCALE),
                      right = cv::imread(dir + name + "_right.pgm", cv::IMREAD_GRAYSCALE);
        if (left.empty() || right.empty()) {
            std::printf("  %s: not readable, skipped\n", name);
            continue;
        }
        SadBlockMatcher sad = sadFor(128);
        const auto map = sad.compute(left, right);
        if (!map)
            continue;
        const FloorGeometry g{700.0, 0.5, left.rows / 2.0};
        double ms = 0;
        const GroundFit fit = timedFit(*map, g, {1.65, 0.0}, {2.0, 20.0}, ms);
        const double t = fit.mount.pitchDeg * std::numbers::pi / 180.0;
        const double a = g.baselineM * std::cos(t) / fit.mount.heightM,
                     b = g.baselineM * g.focalPx * std::sin(t) / fit.mount.heightM;
        std::printf("  %s %dx%d, SAD 128: %s a %.4f px/row, b %+.2f px (horizon at row %.1f), %d rows, %lld inliers; "
                    "%.2f ms\n",
                    name, left.cols, left.rows, fit.fitted ? "line" : "NOT fitted", a, b, g.cy - b / a, fit.rows,
                    static_cast<long long>(fit.inliers), ms);
    }
}

} // namespace

int main()
{
    std::printf("Model name: %s\n", cpuModel().c_str());
    const auto course = readCourseFile(kCourses + "open-floor-pitched.json");
    const auto obstacles = readCourseFile(kCourses + "low-obstacles-pitched.json");
    if (!course || !obstacles) {
        std::printf("%s\n", (!course ? course.error() : obstacles.error()).c_str());
        return 1;
    }
    std::printf("\nCost on open-floor-pitched (0.30 m, 25 deg) scaled, one rendered pair; SAD: SadBlockMatcher defaults (block "
                "15) with a range reaching the nearest floor; label: floorProfile + floorMask; fit: fitGround from "
                "20 %% / 10 deg off; median and min-max in ms over %d runs; %d OpenCV threads\n",
                kRuns, cv::getNumThreads());
    std::printf("%-9s %5s %4s %7s %13s %6s %11s %6s %11s %7s\n", "size", "f", "disp", "sad", "min-max", "label",
                "min-max", "fit", "min-max", "fit/sad");
    timings(*course, 640, 480);
    timings(*course, 1024, 768);

    std::printf("\nAccuracy: the fit on the SAD map of 10 frames driving forward (3 cm a tick), smoothed by "
                "GroundTracker, the given mount (and the bounds) off by the start\n");
    accuracy(*course);
    accuracy(*obstacles);
    accuracy(scaled(*course, 640, 480));

    std::printf("\n");
    kitti();
    std::printf("\n");
    karlsruhe();
    return 0;
}
