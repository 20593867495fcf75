#include "ui/StatusReadouts.h"

#include <QLabel>
#include <QLayout>
#include <QStatusBar>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

constexpr qint64 kRateWindowMs = 2000;

// Tenths below 10 ms, so that a short stage does not read as 0.
QString milliseconds(double ms) { return QString::number(ms, 'f', ms < 10.0 ? 1 : 0); }

} // namespace

QString StatusReadouts::stageLabel(const std::string &stage)
{
    if (stage == "rectify")
        return tr("rectify");
    if (stage == "match")
        return tr("match");
    if (stage == "decide")
        return tr("decide");
    if (stage == "wait")
        return tr("waiting for source");
    return QString::fromStdString(stage);
}

StatusReadouts::StatusReadouts(QStatusBar *bar)
    : m_bar(bar), m_cursor(new QLabel(bar)), m_metrics(new QLabel(bar))
{
    m_cursor->setObjectName(QStringLiteral("cursorReadout"));
    m_metrics->setObjectName(QStringLiteral("metrics"));
    bar->addPermanentWidget(m_cursor);
    bar->addPermanentWidget(m_metrics);
    m_clock.start();
}

void StatusReadouts::countResult()
{
    const qint64 now = m_clock.elapsed();
    m_resultTimes.push_back(now);
    while (!m_resultTimes.empty() && m_resultTimes.front() < now - kRateWindowMs)
        m_resultTimes.pop_front();
}

void StatusReadouts::showMetrics(const PipelineResult &result)
{
    const FrameReport &report = result.frame.report;
    const double fps = m_resultTimes.size() > 1
        ? 1000.0 * double(m_resultTimes.size() - 1) / double(std::max<qint64>(1, m_resultTimes.back() - m_resultTimes.front()))
        : 0.0;
    // The work first, in the order it is done; then the wait for the source, which a paced file
    // or a camera sets and no tuning shortens.
    QStringList parts{tr("%1 fps").arg(fps, 0, 'f', 1)};
    QString waiting;
    for (const auto &[stage, ms] : report.timingsMs) {
        const QString part = tr("%1 %2 ms").arg(stageLabel(stage), milliseconds(ms));
        if (stage == "wait")
            waiting = part;
        else
            parts << part;
    }
    if (!waiting.isEmpty())
        parts << waiting;
    const PipelineMeasurements &m = result.measurements;
    parts << tr("latency %1 ms").arg(m.latencyMs, 0, 'f', 0) << tr("frame %1").arg(report.frame)
          << tr("dropped %1").arg(m.droppedFrames + m.droppedResults);
    // Only a camera that drains its ring skips: files would show a zero that means nothing.
    if (m.skippedFrames > 0)
        parts << tr("camera skipped %1").arg(m.skippedFrames);
    if (m.recording)
        parts << (m.notRecorded == 1 ? tr("recording: 1 frame not recorded")
                                     : tr("recording: %1 frames not recorded").arg(m.notRecorded));
    m_metrics->setText(parts.join(QStringLiteral(" \u00b7 ")));
    // A screenshot run grabs the window right after a result: the bar is laid out now, or the
    // label would keep the last text's width and clip this one.
    if (QLayout *layout = m_bar->layout())
        layout->activate();
}

void StatusReadouts::showCursor(const std::optional<PipelineResult> &shown, QPoint pixel,
                                const std::optional<StereoCalibration> &calibration)
{
    if (!shown || pixel.x() < 0) {
        m_cursor->clear();
        return;
    }
    const DisparityMap &map = shown->frame.disparity;
    if (pixel.x() >= map.width() || pixel.y() >= map.height()) {
        m_cursor->clear();
        return;
    }
    const float d = map.pixels(pixel.y(), pixel.x());
    QString text = tr("x %1 y %2 | ").arg(pixel.x()).arg(pixel.y());
    const DisparityMap &used = shown->frame.decisionMap;
    const bool filled = std::isnan(d) && used.pixels.size == map.pixels.size && !std::isnan(used.pixels(pixel.y(), pixel.x()));
    if (filled) {
        text += tr("no match; filled with d %1 px for the decision").arg(double(used.pixels(pixel.y(), pixel.x())), 0, 'f', 2);
    } else if (std::isnan(d)) {
        text += pixel.x() < map.blindColumns ? tr("blind column: nothing searched") : tr("no match");
    } else {
        text += tr("d %1 px").arg(double(d), 0, 'f', 2);
        if (calibration && d > 0)
            text += tr(" | %1 m").arg(calibration->depthOf(d), 0, 'f', 2);
    }
    m_cursor->setText(text);
}

} // namespace stereoavoid
