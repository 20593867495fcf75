#include "ui/StatusReadouts.h"

#include <QLabel>
#include <QStatusBar>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

constexpr qint64 kRateWindowMs = 2000;

} // namespace

StatusReadouts::StatusReadouts(QStatusBar *bar)
    : m_cursor(new QLabel(bar)), m_metrics(new QLabel(bar))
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
    QString stages;
    for (const auto &[stage, ms] : report.timingsMs)
        stages += QStringLiteral(" %1 %2").arg(QString::fromStdString(stage)).arg(ms, 0, 'f', 1);
    m_metrics->setText(tr("%1 fps |%2 ms | latency %3 ms | frame %4 | dropped %5")
                           .arg(fps, 0, 'f', 1)
                           .arg(stages)
                           .arg(result.measurements.latencyMs, 0, 'f', 0)
                           .arg(report.frame)
                           .arg(result.measurements.droppedFrames + result.measurements.droppedResults));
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
    if (std::isnan(d)) {
        text += pixel.x() < map.blindColumns ? tr("blind column: nothing searched") : tr("no match");
    } else {
        text += tr("d %1 px").arg(double(d), 0, 'f', 2);
        if (calibration && d > 0)
            text += tr(" | %1 m").arg(calibration->depthOf(d), 0, 'f', 2);
    }
    m_cursor->setText(text);
}

} // namespace stereoavoid
