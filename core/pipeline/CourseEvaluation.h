#pragma once

#include "core/decision/SuggestionStabilizer.h"
#include "core/settings/Settings.h"
#include "core/sim/Course.h"
#include "core/sim/SimSource.h"

#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// One closed-loop run of a course with one method: the results of SPEC 4c and the path.
struct CourseRun {
    std::string course;
    DecisionMethod method = DecisionMethod::Multi;
    Settings settings; // in force, the method included
    SimRunResults results;
    std::vector<Pose2> path;
    std::vector<Pose2> collisionPoses;
    long long frames = 0;
};

struct EvaluationOptions {
    Settings settings;          // the method in it is replaced by each method in turn
    std::optional<double> thresholdMetres; // T given in metres: each course's camera makes it pixels
    StabilizerOptions hold;     // --hold-frames, --hold-ms, in simulated time
    long long frameLimit = -1;  // --frames per run; < 0: until the goal or the time limit
    int threads = 0;            // runs at once; 0: one per core
    std::string calibrationFolder; // where the courses' calibrations are saved; empty: the cache
};

// Runs `course` with its camera and robot in the loop, synchronously on the calling thread:
// render, match, decide, drive, until the goal, the time limit or the frame limit. An error
// (the settings do not fit the course's camera) names the course.
std::expected<CourseRun, std::string> runCourse(const Course &course, const EvaluationOptions &options);

// Every course once per method (mean, threshold, multi), independent runs in parallel. Rows come
// back in course order, then method order. `progress` is called as each run ends (from a worker
// thread, one call at a time). The first error ends the evaluation.
using EvaluationProgress = std::function<void(const CourseRun &run, int done, int total)>;
std::expected<std::vector<CourseRun>, std::string> evaluateCourses(const std::vector<Course> &courses,
                                                                   const EvaluationOptions &options,
                                                                   const EvaluationProgress &progress = {});

} // namespace stereoavoid
