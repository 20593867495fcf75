#include "core/io/ReportWriter.h"

#include <QJsonDocument>

#include <cmath>

namespace stereoavoid {

namespace {

const char *const kStages[] = {"wait", "rectify", "match", "ground", "decide"};

QString number(double value) { return std::isfinite(value) ? QString::number(value, 'g', 10) : QString(); }

} // namespace

QString csvField(const QString &text)
{
    if (!text.contains(QLatin1Char(',')) && !text.contains(QLatin1Char('"')) && !text.contains(QLatin1Char('\n')))
        return text;
    QString quoted = text;
    quoted.replace(QLatin1String("\""), QLatin1String("\"\""));
    return QLatin1Char('"') + quoted + QLatin1Char('"');
}

std::expected<std::unique_ptr<ReportWriter>, std::string> ReportWriter::open(const std::string &path)
{
    const QString name = QString::fromStdString(path);
    std::unique_ptr<ReportWriter> writer(new ReportWriter);
    if (name.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive))
        writer->m_format = Format::Csv;
    else if (!name.endsWith(QLatin1String(".jsonl"), Qt::CaseInsensitive))
        return std::unexpected(path + ": a report is FILE.csv or FILE.jsonl");
    writer->m_file.setFileName(name);
    if (!writer->m_file.open(QIODevice::WriteOnly | QIODevice::Truncate))
        return std::unexpected(path + ": cannot be written (" + writer->m_file.errorString().toStdString() + ")");
    if (writer->m_format == Format::Csv) {
        const QByteArray header = csvHeader().join(QLatin1Char(',')).toUtf8() + '\n';
        if (writer->m_file.write(header) != header.size())
            return std::unexpected(path + ": cannot be written");
    }
    return writer;
}

QStringList ReportWriter::csvHeader()
{
    QStringList h{"frame", "source", "width", "height", "method", "threshold", "rate", "invalid", "min_known",
                  "band_top", "band_bottom", "blind_columns", "ground", "ground_height_m", "ground_pitch_deg",
                  "ground_fitted"};
    for (int k = 0; k < kWindowCount; ++k) {
        const QString w = QLatin1String(windowName(k).data());
        for (const char *field : {"x", "width", "pixels", "valid", "sum", "mean", "above", "fraction", "blind", "floor",
                                  "known", "unknown"})
            h << w + QLatin1Char('_') + QLatin1String(field);
    }
    h << "decision_mean" << "decision_threshold" << "decision_multi" << "decision";
    for (const char *stage : kStages)
        h << QStringLiteral("%1_ms").arg(QLatin1String(stage));
    h << "downscale"; // last, so that the columns before keep their places
    return h;
}

QStringList ReportWriter::csvRow(const FrameReport &report)
{
    const FrameStats &s = report.decision.stats;
    const DecisionParameters &p = report.parameters;
    QStringList r{QString::number(report.frame),
                  csvField(QString::fromStdString(report.source)),
                  QString::number(s.width),
                  QString::number(s.height),
                  QLatin1String(toString(p.method).data()),
                  number(p.threshold),
                  number(p.rate),
                  QLatin1String(toString(p.invalid).data()),
                  number(p.minKnown),
                  QString::number(s.rows.top),
                  QString::number(s.rows.bottom),
                  QString::number(s.blindColumns)};
    const GroundOutcome &g = report.decision.ground;
    r << QLatin1String(toString(g.mode).data()) << (g.mount ? number(g.mount->heightM) : QString())
      << (g.mount ? number(g.mount->pitchDeg) : QString()) << QLatin1String(g.fitted ? "true" : "false");
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = s.windows[static_cast<std::size_t>(k)];
        const WindowSummary &m = report.decision.summaries[static_cast<std::size_t>(k)];
        r << QString::number(w.x) << QString::number(w.width) << QString::number(w.pixels) << QString::number(w.valid)
          << number(w.sum) << number(m.mean) << QString::number(m.above) << number(m.fraction) << QString::number(w.blind)
          << QString::number(w.floor) << number(m.known) << QLatin1String(m.unknown ? "true" : "false");
    }
    const Decisions &d = report.decision.decisions;
    r << QLatin1String(toString(d.mean).data()) << QLatin1String(toString(d.threshold).data())
      << QLatin1String(toString(d.multi).data()) << QLatin1String(toString(report.decision.suggestion).data());
    for (const char *stage : kStages) {
        QString value;
        for (const auto &[name, ms] : report.timingsMs)
            if (name == stage)
                value = number(ms);
        r << value;
    }
    r << QString::number(report.downscale);
    return r;
}

std::expected<void, std::string> ReportWriter::write(const FrameReport &report)
{
    const QByteArray line = m_format == Format::Csv ? csvRow(report).join(QLatin1Char(',')).toUtf8() + '\n'
                                                    : QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact) + '\n';
    if (m_file.write(line) != line.size() || !m_file.flush())
        return std::unexpected(m_file.fileName().toStdString() + ": cannot be written (" + m_file.errorString().toStdString()
                               + ")");
    return {};
}

} // namespace stereoavoid
