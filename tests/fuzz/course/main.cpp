// A simulated course file (sim:COURSE.json, --evaluate), parsed in memory, then used as a run
// uses it: its calibration, a rendered pair with exact ground truth (at a small size), the
// decisions on that truth and the robot's motion and collision rules for a few ticks.

#include "core/decision/Decision.h"
#include "core/sim/CourseRenderer.h"
#include "core/sim/SimRobot.h"
#include "tests/fuzz/ScratchFolder.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto course = parseCourse(fuzz::bytesOf(data, size), "fuzz.json");
    if (!course)
        return 0;
    (void)courseCalibration(*course);

    // Rendering costs a ray per pixel: the same camera at about 32x24 pixels keeps an input fast.
    Course small = *course;
    const double k = std::min(1.0, std::sqrt(32.0 * 24.0 / (double(small.camera.width) * small.camera.height)));
    small.camera.width = std::max(16, int(small.camera.width * k));
    small.camera.height = std::max(16, int(small.camera.height * k));
    small.camera.focalPx *= k;
    const CourseRenderer renderer(small);
    SimRobot robot(*course);
    const DecisionParameters parameters;
    constexpr Direction kActs[] = {Direction::Forward, Direction::Left, Direction::Right, Direction::Rotate,
                                   Direction::Stop};
    for (int tick = 0; tick < 6 && !robot.finished(); ++tick) {
        const RenderedFrame frame = renderer.render(robot.pose());
        DisparityMap truth;
        truth.pixels = frame.disparity;
        const FrameDecision decision = evaluate(truth, parameters);
        // The decision on the truth, and every other act in turn, so that each motion rule runs.
        robot.step(tick % 2 == 0 ? decision.suggestion : kActs[(tick / 2) % 5]);
    }
    (void)robot.flipsPerMinute();
    (void)robot.timeS();
    return 0;
}
