#include "ui/DisparityHistogram.h"

#include "ui/AxisTicks.h"
#include "ui/PlotPalette.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

constexpr double kPlotGap = 3.0;
constexpr double kSidePad = 4.0;

QColor mix(const QColor &a, const QColor &b, double t)
{
    const auto channel = [t](int x, int y) { return static_cast<int>(std::lround(x * (1.0 - t) + y * t)); };
    return QColor(channel(a.red(), b.red()), channel(a.green(), b.green()), channel(a.blue(), b.blue()));
}

} // namespace

DisparityHistogram::DisparityHistogram(QWidget *parent)
    : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void DisparityHistogram::setHistograms(const std::array<WindowHistogram, kWindowCount> &histograms,
                                       double maxDisparity, double threshold)
{
    m_histograms = histograms;
    m_maxDisparity = maxDisparity > 0.0 && std::isfinite(maxDisparity) ? maxDisparity : 1.0;
    m_threshold = threshold;
    m_hasData = true;
    update();
}

QRectF DisparityHistogram::plotRect(int window) const
{
    const QFontMetrics metrics(font());
    const double axis = metrics.height() + 5.0; // tick marks and labels under the last plot
    const double available = std::max(3.0, height() - 2.0 - axis - 2.0 * kPlotGap);
    const double plotHeight = std::floor(available / kWindowCount);
    // Half a label of room on the right so that the last tick's label fits.
    const double right = kSidePad + metrics.horizontalAdvance(QStringLiteral("000")) / 2.0;
    return QRectF(kSidePad, 1.0 + window * (plotHeight + kPlotGap), std::max(1.0, width() - kSidePad - right),
                  plotHeight);
}

double DisparityHistogram::xOfDisparity(double disparity) const
{
    const QRectF plot = plotRect(0);
    return plot.left() + disparity / m_maxDisparity * plot.width();
}

QColor DisparityHistogram::barColor() const
{
    // Half way between text and background: a neutral grey on a dark or light palette.
    return mix(palette().color(QPalette::WindowText), palette().color(QPalette::Base), 0.45);
}

// The tint of the disparity view's "above T" mask, so the two views point at the same pixels.
QColor DisparityHistogram::aboveColor() { return QColor(255, 0, 255); }

QColor DisparityHistogram::thresholdColor() const { return palette().color(QPalette::WindowText); }

QSize DisparityHistogram::sizeHint() const { return {300, 200}; }

QSize DisparityHistogram::minimumSizeHint() const
{
    const QFontMetrics metrics(font());
    // Each plot at least tall enough for its label and a few pixels of bars.
    return {metrics.horizontalAdvance(QStringLiteral("center  no match 100 %")) + 16,
            kWindowCount * (metrics.height() * 2) + metrics.height() + 12};
}

void DisparityHistogram::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    const QFontMetrics metrics(font());
    const PlotPalette colours(*this);

    long long tallest = 1; // one shared linear scale
    for (const WindowHistogram &h : m_histograms) {
        for (long long c : h.counts)
            tallest = std::max(tallest, c);
    }

    for (int k = 0; k < kWindowCount; ++k) {
        const QRectF plot = plotRect(k);
        painter.fillRect(plot, colours.base);
        const WindowHistogram &h = m_histograms[k];

        if (m_hasData && h.binWidth > 0.0) {
            for (std::size_t i = 0; i < h.counts.size(); ++i) {
                if (h.counts[i] <= 0)
                    continue;
                const double from = static_cast<double>(i) * h.binWidth;
                const double x0 = xOfDisparity(from);
                const double x1 = std::min(xOfDisparity(from + h.binWidth), plot.right());
                const double barHeight =
                    std::max(1.0, static_cast<double>(h.counts[i]) / static_cast<double>(tallest) * plot.height());
                const bool above = from + h.binWidth / 2.0 > m_threshold;
                painter.fillRect(QRectF(x0, plot.bottom() - barHeight, std::max(1.0, x1 - x0), barHeight),
                                 above ? aboveColor() : barColor());
            }
        }

        if (m_threshold >= 0.0 && m_threshold <= m_maxDisparity) {
            const double x = std::round(xOfDisparity(m_threshold));
            painter.fillRect(QRectF(x - 1.0, plot.top(), 2.0, plot.height()), thresholdColor());
        } else if (std::isfinite(m_threshold)) {
            // T outside the plotted range still shows: a dashed edge pointing to where it is.
            const bool beyond = m_threshold > m_maxDisparity;
            const double x = beyond ? plot.right() - 1.0 : plot.left() + 1.0;
            QPen dashed(thresholdColor(), 2.0, Qt::DashLine);
            painter.setPen(dashed);
            painter.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
            const QString label = beyond ? tr("T %1 \u25B8").arg(m_threshold, 0, 'f', 0) : tr("\u25C2 T %1").arg(m_threshold, 0, 'f', 0);
            const QRectF box(plot.left() + 3, plot.bottom() - metrics.height() - 1, plot.width() - 6, metrics.height());
            painter.drawText(box, (beyond ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignVCenter, label);
        }

        colours.drawFrame(painter, plot);

        // Labels on a veil of the background so that bars under them do not hide them.
        painter.setPen(colours.text);
        const QRectF labelBox(plot.left() + 3, plot.top() + 1, plot.width() - 6, metrics.height());
        const QString name = QString::fromLatin1(windowName(k).data());
        QRectF nameBounds = painter.boundingRect(labelBox, Qt::AlignLeft | Qt::AlignTop, name);
        QColor veil = colours.base;
        veil.setAlpha(170);
        painter.fillRect(nameBounds.adjusted(-2, 0, 2, 0), veil);
        painter.drawText(labelBox, Qt::AlignLeft | Qt::AlignTop, name);
        if (m_hasData) {
            long long pixels = h.invalid;
            for (long long c : h.counts)
                pixels += c;
            const QString invalid = pixels > 0
                ? tr("no match %1 %").arg(100.0 * static_cast<double>(h.invalid) / static_cast<double>(pixels), 0, 'f', 0)
                : tr("no pixels");
            const QRectF bounds = painter.boundingRect(labelBox, Qt::AlignRight | Qt::AlignTop, invalid);
            if (bounds.left() > nameBounds.right() + 6) {
                painter.fillRect(bounds.adjusted(-2, 0, 2, 0), veil);
                painter.drawText(labelBox, Qt::AlignRight | Qt::AlignTop, invalid);
            }
        }
    }

    if (!m_hasData) {
        painter.setPen(colours.text);
        painter.drawText(plotRect(CenterWindow), Qt::AlignCenter, tr("no data"));
    }

    // The x axis, in px of disparity, under the last plot; labels that would overlap are left out.
    const QRectF last = plotRect(kWindowCount - 1);
    const double labelWidth = metrics.horizontalAdvance(QStringLiteral("000")) + 10.0;
    const double step = niceStep(m_maxDisparity / std::max(1.0, std::floor(last.width() / labelWidth)));
    const QString unit = QStringLiteral("px");
    const QRectF unitBox(last.right() - metrics.horizontalAdvance(unit), last.bottom() + 4.0,
                         metrics.horizontalAdvance(unit), metrics.height());
    painter.setPen(colours.text);
    painter.drawText(unitBox, Qt::AlignRight | Qt::AlignTop, unit);
    double previousRight = -1e9;
    for (double i = 0.0; i * step <= m_maxDisparity + 1e-9; i += 1.0) {
        const double d = i * step;
        const double x = xOfDisparity(d);
        painter.setPen(colours.tick);
        painter.drawLine(QPointF(x, last.bottom() + 1.0), QPointF(x, last.bottom() + 4.0));
        const QString label = QString::number(d, 'g', 6);
        const double w = metrics.horizontalAdvance(label);
        const QRectF box(std::max(0.0, x - w / 2.0), last.bottom() + 4.0, w, metrics.height());
        if (box.left() < previousRight + 4.0 || box.intersects(unitBox.adjusted(-4, 0, 0, 0)))
            continue;
        painter.setPen(colours.text);
        painter.drawText(box, Qt::AlignCenter, label);
        previousRight = box.right();
    }
}

} // namespace stereoavoid
