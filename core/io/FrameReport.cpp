#include "core/io/FrameReport.h"

#include <QJsonArray>
#include <QString>

#include <cmath>

namespace stereoavoid {

namespace {

QString text(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

QJsonValue finiteOrNull(double value) { return std::isfinite(value) ? QJsonValue(value) : QJsonValue(); }

} // namespace

QJsonObject toJson(const FrameReport &report)
{
    const FrameStats &stats = report.decision.stats;
    QJsonArray windows;
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = stats.windows[k];
        const WindowSummary &s = report.decision.summaries[k];
        QJsonObject window{
            {"name", text(windowName(k))},
            {"x", w.x},
            {"width", w.width},
            {"pixels", static_cast<qint64>(w.pixels)},
            {"valid", static_cast<qint64>(w.valid)},
            {"sum", w.sum},
            {"mean", finiteOrNull(s.mean)},
            {"above", static_cast<qint64>(s.above)},
            {"fraction", s.fraction},
            {"blind", static_cast<qint64>(w.blind)},
            {"floor", static_cast<qint64>(w.floor)},
            {"filled", static_cast<qint64>(w.filled)},
            {"known", s.known},
            {"unknown", s.unknown},
        };
        if (report.calibration)
            window.insert("mean_depth_m", finiteOrNull(report.calibration->depthOf(s.mean)));
        windows.append(window);
    }

    const Decisions &d = report.decision.decisions;
    QJsonObject timings;
    for (const auto &[stage, ms] : report.timingsMs)
        timings.insert(text(stage), ms);

    QJsonArray warnings;
    for (const std::string &w : report.warnings)
        warnings.append(text(w));

    const DecisionParameters &p = report.parameters;
    QJsonObject object{
        {"frame", static_cast<qint64>(report.frame)},
        {"source", text(report.source)},
        {"width", stats.width},
        {"height", stats.height},
        {"method", text(toString(p.method))},
        {"threshold", p.threshold},
        {"rate", p.rate},
        {"invalid", text(toString(p.invalid))},
        {"min_known", p.minKnown},
        {"fill", QJsonObject{{"mode", text(toString(p.fill.mode))}, {"max_run_px", p.fill.maxRun}}},
        {"band", QJsonArray{stats.rows.top, stats.rows.bottom}},
        {"windows", windows},
        {"decisions", QJsonObject{{"mean", text(toString(d.mean))},
                                  {"threshold", text(toString(d.threshold))},
                                  {"multi", text(toString(d.multi))}}},
        {"decision", text(toString(report.decision.suggestion))},
        {"timing_ms", timings},
        {"warnings", warnings},
        {"blind_columns", stats.blindColumns},
        {"downscale", report.downscale},
    };
    const GroundOutcome &g = report.decision.ground;
    QJsonObject ground{{"mode", text(toString(g.mode))},
                       {"height_m", g.mount ? QJsonValue(g.mount->heightM) : QJsonValue()},
                       {"pitch_deg", g.mount ? QJsonValue(g.mount->pitchDeg) : QJsonValue()},
                       {"fitted", g.fitted},
                       {"tolerance_px", p.ground.tolerancePx}};
    if (!g.unavailable.empty())
        ground.insert("unavailable", text(g.unavailable));
    object.insert("ground", ground);
    if (report.calibration) {
        const StereoCalibration &c = *report.calibration;
        object.insert("calibration", QJsonObject{{"focal_px", c.focalLength()},
                                                 {"baseline_m", c.baseline()},
                                                 {"threshold_m", finiteOrNull(c.depthOf(p.threshold))}});
    }
    if (report.simulation) {
        const SimulationReport &sim = *report.simulation;
        const Decisions &gt = sim.groundTruth;
        object.insert("sim", QJsonObject{{"x", sim.x},
                                         {"y", sim.y},
                                         {"heading_deg", sim.headingDeg},
                                         {"collisions", sim.collisions},
                                         {"gt_decisions", QJsonObject{{"mean", text(toString(gt.mean))},
                                                                      {"threshold", text(toString(gt.threshold))},
                                                                      {"multi", text(toString(gt.multi))}}}});
    }
    return object;
}

} // namespace stereoavoid
