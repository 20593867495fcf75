#include "app/SweepOutput.h"

#include "core/base/FileWrite.h"
#include "core/io/ReportWriter.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

namespace stereoavoid {

namespace {

QString name(Direction d) { return QLatin1String(toString(d).data()); }

// The mount a setting used (fitted or given); empty without one.
QString mountPart(const GroundOutcome &ground, double CameraMount::*part)
{
    return ground.mount ? QString::number((*ground.mount).*part, 'g', 10) : QString();
}

} // namespace

std::expected<std::unique_ptr<SweepOutput>, std::string> SweepOutput::open(const QString &base,
                                                                          std::vector<SweepSetting> settings,
                                                                          PlotWriter plot)
{
    std::unique_ptr<SweepOutput> out(new SweepOutput);
    const QFileInfo info(base.isEmpty() ? QStringLiteral("sweep.csv") : base);
    out->m_base = info.dir().filePath(info.completeBaseName());
    out->m_settings = std::move(settings);
    out->m_plot = std::move(plot);
    for (const SweepSetting &s : out->m_settings)
        out->m_counts.push_back(SweepCount{s.label, {}});
    out->m_rows.setFileName(out->m_base + QStringLiteral(".csv"));
    if (!out->m_rows.open(QIODevice::WriteOnly | QIODevice::Truncate))
        return std::unexpected(out->m_rows.fileName().toStdString() + ": cannot be written ("
                               + out->m_rows.errorString().toStdString() + ")");
    out->m_rows.write("setting,method,threshold,rate,invalid,min_known,ground,camera_height_m,camera_pitch_deg,"
                      "ground_tolerance,frame,source,decision_mean,"
                      "decision_threshold,decision_multi,decision\n");
    return out;
}

std::expected<void, std::string> SweepOutput::add(const FrameResult &frame)
{
    QByteArray rows;
    for (std::size_t i = 0; i < m_settings.size(); ++i) {
        const DecisionParameters p = m_settings[i].settings.decisionParameters();
        const FrameResult decided = m_analyzer.decideAgain(frame, p);
        const Decisions &d = decided.report.decision.decisions;
        m_counts[i].add(decided.report.decision.suggestion);
        const QStringList row{csvField(QString::fromStdString(m_settings[i].label)),
                              QLatin1String(toString(p.method).data()),
                              QString::number(p.threshold, 'g', 10),
                              QString::number(p.rate, 'g', 10),
                              QLatin1String(toString(p.invalid).data()),
                              QString::number(p.minKnown, 'g', 10),
                              QLatin1String(toString(p.ground.mode).data()),
                              mountPart(decided.report.decision.ground, &CameraMount::heightM),
                              mountPart(decided.report.decision.ground, &CameraMount::pitchDeg),
                              QString::number(p.ground.tolerancePx, 'g', 10),
                              QString::number(frame.report.frame),
                              csvField(QString::fromStdString(frame.report.source)),
                              name(d.mean),
                              name(d.threshold),
                              name(d.multi),
                              name(decided.report.decision.suggestion)};
        rows += row.join(QLatin1Char(',')).toUtf8() + '\n';
    }
    if (m_rows.write(rows) != rows.size() || !m_rows.flush())
        return std::unexpected(m_rows.fileName().toStdString() + ": cannot be written");
    return {};
}

std::expected<void, std::string> SweepOutput::finish(QStringList *summaryLines)
{
    m_rows.close();
    QByteArray summary = "setting,frames,forward,left,right,rotate,stop\n";
    for (const SweepCount &c : m_counts) {
        QStringList fields{csvField(QString::fromStdString(c.label)), QString::number(c.total())};
        QJsonObject line{{"setting", QString::fromStdString(c.label)}, {"frames", c.total()}};
        for (int d = 0; d < kDirectionCount; ++d) {
            fields << QString::number(c.counts[std::size_t(d)]);
            line.insert(QLatin1String(toString(static_cast<Direction>(d)).data()), c.counts[std::size_t(d)]);
        }
        summary += fields.join(QLatin1Char(',')).toUtf8() + '\n';
        if (summaryLines)
            *summaryLines << QString::fromUtf8(QJsonDocument(line).toJson(QJsonDocument::Compact));
    }
    if (!writeWholeFile(summaryPath(), summary))
        return std::unexpected(summaryPath().toStdString() + ": cannot be written");
    if (m_plot) {
        const QString title = QStringLiteral("Suggestions per setting (%1 frames)").arg(m_counts.empty() ? 0 : m_counts[0].total());
        if (!m_plot(m_counts, title, plotPath()))
            return std::unexpected(plotPath().toStdString() + ": cannot be written");
    }
    return {};
}

} // namespace stereoavoid
