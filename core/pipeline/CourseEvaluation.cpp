#include "core/pipeline/CourseEvaluation.h"

#include "core/calibration/CalibrationReader.h"
#include "core/pipeline/FrameAnalyzer.h"
#include "core/stereo/Rectifier.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

namespace stereoavoid {

namespace {

constexpr DecisionMethod kMethods[] = {DecisionMethod::Mean, DecisionMethod::Threshold, DecisionMethod::Multi};

} // namespace

std::expected<CourseRun, std::string> runCourse(const Course &course, const EvaluationOptions &options)
{
    SimSource::Options sourceOptions;
    sourceOptions.paced = false;
    sourceOptions.calibrationFolder = options.calibrationFolder;
    SimSource source(course, sourceOptions);
    if (auto opened = source.open(); !opened)
        return std::unexpected(opened.error());
    auto calibration = readCalibration(source.calibrationFile());
    if (!calibration)
        return std::unexpected(course.source + ": " + calibration.error());

    Settings settings = options.settings;
    if (options.thresholdMetres)
        settings.decision.threshold = disparityAtDownscale(*calibration, *options.thresholdMetres, settings.downscale);
    FrameAnalyzer analyzer;
    if (auto applied = analyzer.setSettings(settings); !applied)
        return std::unexpected(course.source + ": " + applied.error());
    analyzer.setCalibration(std::move(*calibration));
    analyzer.setSourceMount(source.cameraMount());

    CourseRun run;
    run.course = course.name;
    run.method = options.settings.decision.method;
    run.settings = settings;
    RobotDrive &robot = *source.robotDrive();
    while (options.frameLimit < 0 || run.frames < options.frameLimit) {
        auto pair = source.grab(std::chrono::seconds(5));
        if (!pair) {
            if (pair.error().kind == GrabError::Kind::EndOfStream)
                break;
            return std::unexpected(pair.error().message);
        }
        auto frame = analyzer.analyze(*pair);
        if (!frame)
            return std::unexpected(frame.error());
        robot.drive(DriveCommand{pair->sequence, frame->report.decision.suggestion, options.hold, false});
        ++run.frames;
    }
    const SimSnapshot end = source.snapshot();
    run.results = end.results;
    run.path = end.path;
    run.collisionPoses = end.collisionPoses;
    return run;
}

std::expected<std::vector<CourseRun>, std::string> evaluateCourses(const std::vector<Course> &courses,
                                                                   const EvaluationOptions &options,
                                                                   const EvaluationProgress &progress)
{
    struct Task {
        const Course *course;
        DecisionMethod method;
    };
    std::vector<Task> tasks;
    for (const Course &course : courses)
        for (const DecisionMethod method : kMethods)
            tasks.push_back({&course, method});

    std::vector<std::optional<CourseRun>> runs(tasks.size());
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::mutex mutex; // the error, the progress count and the callback
    std::string error;
    int done = 0;
    const auto work = [&] {
        for (std::size_t i = next++; i < tasks.size() && !failed; i = next++) {
            EvaluationOptions own = options;
            own.settings.decision.method = tasks[i].method;
            auto run = runCourse(*tasks[i].course, own);
            const std::lock_guard lock(mutex);
            if (!run) {
                if (!failed.exchange(true))
                    error = run.error();
                return;
            }
            runs[i] = std::move(*run);
            ++done;
            if (progress)
                progress(*runs[i], done, static_cast<int>(tasks.size()));
        }
    };
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t workers = std::min<std::size_t>(tasks.size(), options.threads > 0 ? options.threads : cores);
    std::vector<std::jthread> threads;
    for (std::size_t w = 1; w < workers; ++w)
        threads.emplace_back(work);
    work();
    threads.clear(); // joins
    if (failed)
        return std::unexpected(error);
    std::vector<CourseRun> rows;
    for (auto &run : runs)
        rows.push_back(std::move(*run));
    return rows;
}

} // namespace stereoavoid
