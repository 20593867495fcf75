#include "core/pipeline/FrameAnalyzer.h"

#include "core/base/Stopwatch.h"
#include "core/decision/Decision.h"
#include "core/settings/SettingsCheck.h"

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
    if (auto allowed = checkDownscale(settings.downscale); !allowed)
        return allowed;
    if (auto applied = m_processor.setMatcherParameters(settings.matcher); !applied)
        return applied;
    (void)m_processor.setDownscale(settings.downscale);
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
    result.view = std::move(frame->view);
    result.rawLeft = pair.left;
    result.rawRight = pair.right;
    result.disparity = std::move(frame->disparity);
    result.captureTimestampUs = pair.timestampUs;
    result.report.frame = pair.sequence;
    result.report.source = pair.origin;
    result.report.downscale = m_processor.downscale();
    // At the processed size: its focal length and every distance beside a disparity are in processed pixels.
    result.report.calibration = m_processor.processedCalibration();
    result.report.timingsMs = {{"rectify", frame->rectifyMs}, {"match", frame->matchMs}};
    result.sourceMount = m_sourceMount;
    if (const auto &calibration = m_processor.processedCalibration())
        result.floorGeometry = floorGeometryOf(*calibration, {result.disparity.width(), result.disparity.height()});
    if (pair.truth) {
        result.groundTruth = groundTruthAt(*pair.truth, result.disparity);
        result.report.simulation = SimulationReport{pair.truth->x, pair.truth->y, pair.truth->headingDeg,
                                                    pair.truth->collisions, {}};
    }
    const DecisionParameters parameters = m_settings.decisionParameters();
    const GroundParameters &ground = parameters.ground;
    const std::optional<CameraMount> given = resolveMount(ground, result.sourceMount);
    if (ground.mode == GroundMode::Fit && given && result.floorGeometry) {
        // The fit of this frame, smoothed with the frames before; decideAgain keeps it.
        const auto start = std::chrono::steady_clock::now();
        if (m_trackedMount != given) {
            m_groundTracker.reset();
            m_trackedMount = given;
        }
        const GroundFit fit = fitGround(result.disparity, *result.floorGeometry,
                                        m_groundTracker.estimate().value_or(*given), *given, ground.tolerancePx);
        result.report.parameters = parameters;
        result.report.decision.ground.mode = GroundMode::Fit;
        result.report.decision.ground.mount = m_groundTracker.update(fit, *given);
        result.report.decision.ground.fitted = fit.fitted;
        setTiming(result.report, "ground", millisecondsSince(start));
    }
    result = decideAgain(result, parameters);
    result.report.warnings = m_health.update(result.report.decision.stats);
    if (!result.report.decision.ground.unavailable.empty())
        result.report.warnings.push_back(result.report.decision.ground.unavailable);
    return result;
}

GroundOutcome FrameAnalyzer::groundFor(const FrameResult &previous, const DecisionParameters &parameters) const
{
    const GroundParameters &p = parameters.ground;
    GroundOutcome outcome;
    outcome.mode = p.mode;
    outcome.mount = resolveMount(p, previous.sourceMount);
    if (p.mode == GroundMode::Off)
        return outcome;
    // The start-up check (SettingsCheck), again for this frame: a source opened later may lack them.
    if (auto usable = checkGround(p, previous.floorGeometry.has_value(), previous.sourceMount); !usable) {
        outcome.unavailable = usable.error() + "; the floor counts as obstacles meanwhile";
        return outcome;
    }
    const FloorGeometry &geometry = *previous.floorGeometry;
    if (p.mode == GroundMode::Fit) {
        const GroundOutcome &before = previous.report.decision.ground;
        // The frame's own fit is kept while it started from the same mount; another mount given
        // (a sweep over it, an edit) fits this frame again from there.
        const bool sameStart = resolveMount(previous.report.parameters.ground, previous.sourceMount) == outcome.mount
            && previous.report.parameters.ground.tolerancePx == p.tolerancePx;
        if (before.mode == GroundMode::Fit && before.mount && before.unavailable.empty() && sameStart) {
            outcome.mount = before.mount; // this frame's fit, smoothed (analyze)
            outcome.fitted = before.fitted;
        } else {
            // Switched to fit on a frame analysed without it: this frame's fit alone.
            const GroundFit fit = fitGround(previous.disparity, geometry, *outcome.mount, *outcome.mount, p.tolerancePx);
            outcome.mount = fit.mount;
            outcome.fitted = fit.fitted;
        }
    }
    outcome.floor = floorProfile(geometry, *outcome.mount, previous.disparity.height(), p.tolerancePx);
    return outcome;
}

cv::Mat1f FrameAnalyzer::decisionPixels(cv::Size size) const
{
    constexpr std::size_t kKept = 8; // results in flight: queued, shown, recorded
    for (cv::Mat1f &pixels : m_decisionPixels) {
        // Held by this list alone: no result shares it (reference counts are atomic).
        if (pixels.size() == size && pixels.u != nullptr && pixels.u->refcount == 1)
            return pixels;
    }
    cv::Mat1f fresh(size);
    if (m_decisionPixels.size() >= kKept)
        m_decisionPixels.erase(m_decisionPixels.begin());
    m_decisionPixels.push_back(fresh);
    return fresh;
}

FrameResult FrameAnalyzer::decideAgain(const FrameResult &previous, const DecisionParameters &parameters) const
{
    FrameResult result = previous;
    const auto start = std::chrono::steady_clock::now();
    result.report.parameters = parameters;
    result.decisionMap = result.disparity; // shares the pixels: nothing to fill
    if (parameters.fill.mode != FillMode::Off) {
        result.decisionMap = {};
        result.decisionMap.pixels = decisionPixels(result.disparity.pixels.size());
        fillForDecision(result.disparity, parameters.fill, result.decisionMap);
        setTiming(result.report, "fill", millisecondsSince(start));
    }
    const auto decideStart = std::chrono::steady_clock::now();
    result.report.decision =
        evaluate(result.decisionMap, result.disparity, parameters, groundFor(previous, parameters));
    if (result.report.simulation && !result.groundTruth.empty()) {
        // The exact map has no holes to fill.
        DecisionParameters exact = parameters;
        exact.fill.mode = FillMode::Off;
        result.report.simulation->groundTruth = evaluate(result.groundTruth, exact, result.report.decision.ground).decisions;
    }
    setTiming(result.report, "decide", millisecondsSince(decideStart));
    return result;
}

} // namespace stereoavoid
