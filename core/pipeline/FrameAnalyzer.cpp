#include "core/pipeline/FrameAnalyzer.h"

#include "core/base/Stopwatch.h"
#include "core/decision/Decision.h"

#include <opencv2/imgproc.hpp>

#include <chrono>

namespace stereoavoid {

namespace {

void setTiming(FrameReport &report, const std::string &stage, double ms)
{
    for (auto &[name, value] : report.timingsMs) {
        if (name == stage) {
            value = ms;
            return;
        }
    }
    report.timingsMs.emplace_back(stage, ms);
}

// The exact map at the processed size: a downscaled frame has disparities divided too.
DisparityMap groundTruthAt(const FrameTruth &truth, const DisparityMap &processed)
{
    DisparityMap map;
    if (truth.disparity.size() == processed.pixels.size()) {
        map.pixels = truth.disparity.clone();
    } else {
        cv::Mat resized;
        cv::resize(truth.disparity, resized, processed.pixels.size(), 0, 0, cv::INTER_NEAREST);
        map.pixels = cv::Mat1f(resized * (static_cast<double>(processed.width()) / truth.disparity.cols));
    }
    return map;
}

} // namespace

std::expected<void, std::string> FrameAnalyzer::setSettings(const Settings &settings)
{
    if (auto applied = m_processor.setMatcherParameters(settings.matcher); !applied)
        return applied;
    m_settings = settings;
    return {};
}

void FrameAnalyzer::setCalibration(std::optional<StereoCalibration> calibration)
{
    m_processor.setCalibration(std::move(calibration));
}

std::expected<FrameResult, std::string> FrameAnalyzer::analyze(const CapturedPair &pair)
{
    auto frame = m_processor.process(pair.left, pair.right);
    if (!frame)
        return std::unexpected(pair.origin + ": " + frame.error());

    FrameResult result;
    result.reference = std::move(frame->rectifiedLeft);
    result.rectifiedRight = std::move(frame->rectifiedRight);
    result.rawLeft = pair.left;
    result.rawRight = pair.right;
    result.disparity = std::move(frame->disparity);
    result.captureTimestampUs = pair.timestampUs;
    result.report.frame = pair.sequence;
    result.report.source = pair.origin;
    result.report.calibration = m_processor.calibration();
    result.report.timingsMs = {{"rectify", frame->rectifyMs}, {"match", frame->matchMs}};
    if (pair.truth) {
        result.groundTruth = groundTruthAt(*pair.truth, result.disparity);
        result.report.simulation = SimulationReport{pair.truth->x, pair.truth->y, pair.truth->headingDeg,
                                                    pair.truth->collisions, {}};
    }
    result = decideAgain(result, m_settings.decisionParameters());
    result.report.warnings = m_health.update(result.report.decision.stats);
    return result;
}

FrameResult FrameAnalyzer::decideAgain(const FrameResult &previous, const DecisionParameters &parameters) const
{
    FrameResult result = previous;
    const auto start = std::chrono::steady_clock::now();
    result.report.parameters = parameters;
    result.report.decision = evaluate(result.disparity, parameters);
    if (result.report.simulation && !result.groundTruth.empty())
        result.report.simulation->groundTruth = evaluate(result.groundTruth, parameters).decisions;
    setTiming(result.report, "decide", millisecondsSince(start));
    return result;
}

} // namespace stereoavoid
