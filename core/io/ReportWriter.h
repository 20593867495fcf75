#pragma once

#include "core/io/FrameReport.h"

#include <QFile>

#include <expected>
#include <memory>
#include <string>

namespace stereoavoid {

// One row per frame (--report FILE): FILE.jsonl holds the headless JSON objects, one a line;
// FILE.csv the same numbers as columns (source, per-window statistics, the three decisions,
// the timings). Rows are flushed as they are written, so a report of an interrupted run holds
// every frame that was reported.
class ReportWriter
{
public:
    static std::expected<std::unique_ptr<ReportWriter>, std::string> open(const std::string &path);

    std::expected<void, std::string> write(const FrameReport &report);
    static QStringList csvHeader();
    static QStringList csvRow(const FrameReport &report);

private:
    enum class Format { JsonLines, Csv };
    ReportWriter() = default;

    QFile m_file;
    Format m_format = Format::JsonLines;
};

// A CSV field: quoted when it holds a comma, a quote or a line break.
QString csvField(const QString &text);

} // namespace stereoavoid
