// CourseRenderer: time to ray-cast one 640x480 pair (both views and the ground truth) for a
// corridor-like course of 6 objects and a garden of 200 thin posts, beside the project's SAD
// matcher (its defaults: 256 disparities, block 15) on the same rendered pair, which the renderer
// must stay well below in a closed loop. Prints figures and ratios; asserts nothing.
#include "BenchmarkTiming.h"
#include "core/sim/CourseRenderer.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace stereoavoid;

namespace {

constexpr int kRuns = 15;

const char *const kCorridor = R"({"name": "corridor",
 "camera": {"width": 640, "height": 480, "focal_px": 500, "baseline_m": 0.12, "height_m": 0.40, "pitch_deg": 5},
 "robot": {"radius_m": 0.25, "speed_mps": 0.30, "turn_dps": 45, "rate_hz": 10},
 "start": {"x": 0, "y": 0, "heading_deg": 0},
 "goal": {"x": 10, "y": 0, "radius_m": 0.5},
 "objects": [
   {"type": "box", "x": 3, "y": 0.5, "width": 0.6, "depth": 0.6, "height": 0.8, "yaw_deg": 20},
   {"type": "cylinder", "x": 5, "y": -0.4, "radius": 0.2, "height": 1.0, "texture": "plain"},
   {"type": "cylinder", "x": 2.5, "y": -0.8, "radius": 0.15, "height": 0.6, "texture": "checker"},
   {"type": "wall", "x1": -1, "y1": 1.5, "x2": 12, "y2": 1.5, "height": 1.2},
   {"type": "wall", "x1": -1, "y1": -1.5, "x2": 12, "y2": -1.5, "height": 1.2, "texture": "checker"},
   {"type": "wall", "x1": 12, "y1": -1.5, "x2": 12, "y2": 1.5, "height": 1.2, "texture": "plain"}]})";

// 200 posts of 3 cm radius scattered over a 10 x 10 m garden in front of the start, placed by an
// integer hash so that every machine times the same scene.
Course garden()
{
    auto course = parseCourse(kCorridor, "bench:garden");
    Course c = *course;
    c.name = "garden";
    c.objects.clear();
    std::uint64_t state = 12345;
    auto next = [&state] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int i = 0; i < 200; ++i) {
        CourseObject post;
        post.type = CourseObject::Type::Cylinder;
        post.x = 1.0 + 10.0 * next();
        post.y = -5.0 + 10.0 * next();
        post.radius = 0.03;
        post.height = 0.5 + next();
        c.objects.push_back(post);
    }
    return c;
}

struct Spread {
    double median, min, max;
};

Spread spread(const std::vector<double> &t)
{
    return {median(t), *std::min_element(t.begin(), t.end()), *std::max_element(t.begin(), t.end())};
}

void bench(const Course &course)
{
    const CourseRenderer renderer(course);
    SadBlockMatcher sad; // the project's defaults
    RenderedFrame frame = renderer.render(course.start);
    (void)sad.compute(frame.left, frame.right); // warm-up: buffers, caches, threads
    std::vector<double> render, match;
    for (int i = 0; i < kRuns; ++i) {
        // As in the closed loop: the last frame is still held while the next one is rendered.
        auto start = Clock::now();
        frame = renderer.render(course.start);
        render.push_back(millisecondsSince(start));
        start = Clock::now();
        (void)sad.compute(frame.left, frame.right);
        match.push_back(millisecondsSince(start));
    }
    const Spread r = spread(render), m = spread(match);
    std::printf("%-9s %4zu %8.2f %7.2f %7.2f %8.2f %7.2f %7.2f %10.3f\n", course.name.c_str(), course.objects.size(),
                r.median, r.min, r.max, m.median, m.min, m.max, r.median / m.median);
}

} // namespace

int main()
{
    std::printf("Model name: %s\n", cpuModel().c_str());
    std::printf("render: one 640x480 pair (both views and the left ground truth), f 500 px, pitch 5; sad: SadBlockMatcher defaults (%d disparities, block "
                "%d) on that pair; %d OpenCV threads; median, min, max in ms over %d runs (the two alternate)\n",
                MatcherParameters::defaultsFor(MatcherKind::Sad).range.numDisparities,
                MatcherParameters::defaultsFor(MatcherKind::Sad).blockSize, cv::getNumThreads(), kRuns);
    std::printf("%-9s %4s %8s %7s %7s %8s %7s %7s %10s\n", "course", "objs", "render", "min", "max", "sad", "min", "max",
                "render/sad");
    const auto corridor = parseCourse(kCorridor, "bench:corridor");
    if (!corridor) {
        std::printf("%s\n", corridor.error().c_str());
        return 1;
    }
    bench(*corridor);
    bench(garden());
    return 0;
}
