#pragma once

#include "core/pipeline/FrameAnalyzer.h"
#include "core/settings/ParameterSweep.h"

#include <QFile>
#include <QString>

#include <expected>
#include <functional>
#include <string>
#include <vector>

namespace stereoavoid {

// The files of a sweep: BASE.csv (a row per setting and frame), BASE-summary.csv (per setting,
// how many frames went each way) and BASE-summary.png (that summary as a plot).
class SweepOutput
{
public:
    using PlotWriter = std::function<bool(const std::vector<SweepCount> &, const QString &title, const QString &path)>;

    // `base` is the --report path (its extension is dropped) or "sweep".
    static std::expected<std::unique_ptr<SweepOutput>, std::string> open(const QString &base,
                                                                        std::vector<SweepSetting> settings,
                                                                        PlotWriter plot);

    // Decides the frame's map again under every setting.
    std::expected<void, std::string> add(const FrameResult &frame);
    // Writes the summary and the plot; the summary's rows also go to `summaryLines` as JSON.
    std::expected<void, std::string> finish(QStringList *summaryLines);

    const std::vector<SweepCount> &counts() const { return m_counts; }
    QString csvPath() const { return m_rows.fileName(); }
    QString summaryPath() const { return m_base + QStringLiteral("-summary.csv"); }
    QString plotPath() const { return m_base + QStringLiteral("-summary.png"); }

private:
    SweepOutput() = default;

    QString m_base;
    std::vector<SweepSetting> m_settings;
    std::vector<SweepCount> m_counts;
    PlotWriter m_plot;
    QFile m_rows;
    FrameAnalyzer m_analyzer; // only its decision step is used
};

} // namespace stereoavoid
