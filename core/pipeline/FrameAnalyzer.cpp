#include "core/pipeline/FrameAnalyzer.h"

#include "core/base/Stopwatch.h"
#include "core/decision/Decision.h"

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
    setTiming(result.report, "decide", millisecondsSince(start));
    return result;
}

} // namespace stereoavoid
