#include "ui/ColorBar.h"

#include "ui/AxisTicks.h"
#include "ui/PlotPalette.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

QString metres(double z)
{
    if (z >= 100.0)
        return QString::number(z, 'f', 0);
    if (z >= 10.0)
        return QString::number(z, 'f', 1);
    return QString::number(z, 'f', 2);
}

} // namespace

ColorBar::ColorBar(QWidget *parent)
    : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Expanding);
}

void ColorBar::setRange(double minDisparity, double maxDisparity)
{
    if (!std::isfinite(minDisparity) || !std::isfinite(maxDisparity))
        return;
    m_colorizer = DisparityColorizer(minDisparity, maxDisparity);
    m_gradientStale = true;
    update();
}

void ColorBar::setThreshold(double t)
{
    m_threshold = t;
    update();
}

void ColorBar::setDepthScale(std::optional<double> focalTimesBaseline)
{
    if (focalTimesBaseline && !(*focalTimesBaseline > 0.0 && std::isfinite(*focalTimesBaseline)))
        focalTimesBaseline.reset();
    m_depthScale = focalTimesBaseline;
    updateGeometry(); // the labels grow or shrink
    update();
}

QRectF ColorBar::barRect() const
{
    const QFontMetrics metrics(font());
    const double left = metrics.horizontalAdvance(QStringLiteral("T")) + 8.0; // room for the T label
    const double barWidth = std::max(12, metrics.height());
    const double top = std::ceil(metrics.height() / 2.0) + 1.0; // half of the top tick label
    const QRectF swatch = invalidSwatchRect();
    const double bottom = swatch.top() - metrics.height(); // clear of the bottom tick label
    return QRectF(left, top, barWidth, std::max(1.0, bottom - top));
}

QRectF ColorBar::invalidSwatchRect() const
{
    const QFontMetrics metrics(font());
    const double left = metrics.horizontalAdvance(QStringLiteral("T")) + 8.0;
    const double side = std::max(12, metrics.height());
    return QRectF(left, height() - 2.0 - metrics.height(), side, metrics.height());
}

double ColorBar::yOfDisparity(double disparity) const
{
    const QRectF bar = barRect();
    const double span = maxDisparity() - minDisparity();
    return bar.top() + (maxDisparity() - disparity) / span * bar.height();
}

QString ColorBar::tickLabel(double disparity) const
{
    const bool whole = std::abs(disparity - std::round(disparity)) < 1e-6;
    QString text = QStringLiteral("%1 px").arg(disparity, 0, 'f', whole ? 0 : 1);
    if (m_depthScale) {
        if (disparity == 0.0)
            text += QStringLiteral("  inf");
        else if (disparity > 0.0)
            text += QStringLiteral("  %1 m").arg(metres(*m_depthScale / disparity));
        // A negative disparity lies beyond infinity: no distance to give.
    }
    return text;
}

int ColorBar::labelX() const
{
    return static_cast<int>(std::ceil(barRect().right())) + 7; // after a 4 px tick
}

QSize ColorBar::sizeHint() const
{
    const QFontMetrics metrics(font());
    const QString widest = m_depthScale ? QStringLiteral("-000 px  00.00 m") : QStringLiteral("-000 px");
    const int labels = std::max(metrics.horizontalAdvance(widest), metrics.horizontalAdvance(tr("no match")));
    const int left = metrics.horizontalAdvance(QStringLiteral("T")) + 8 + std::max(12, metrics.height()) + 7;
    return {left + labels + 4, std::max(240, metrics.height() * 14)};
}

QSize ColorBar::minimumSizeHint() const
{
    const QFontMetrics metrics(font());
    return {sizeHint().width(), metrics.height() * 8};
}

void ColorBar::updateGradient(int rows)
{
    m_gradient = QImage(1, rows, QImage::Format_RGB32);
    const double lo = minDisparity();
    const double hi = maxDisparity();
    for (int i = 0; i < rows; ++i) {
        const double d = hi - (i + 0.5) / rows * (hi - lo); // row centres, top = largest
        m_gradient.setPixelColor(0, i, m_colorizer.colorOf(d));
    }
    m_gradientStale = false;
}

void ColorBar::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    const QFontMetrics metrics(font());
    const PlotPalette colours(*this);
    const QRectF bar = barRect();

    const int rows = std::max(1, static_cast<int>(std::lround(bar.height() * devicePixelRatioF())));
    if (m_gradientStale || m_gradient.height() != rows)
        updateGradient(rows);
    painter.drawImage(bar, m_gradient); // a 1 px wide column stretched: exact colours, no blending

    colours.drawFrame(painter, bar);

    // Ticks at round disparities, as many as fit with a line of space between labels.
    const double lo = minDisparity();
    const double hi = maxDisparity();
    const int fit = std::max(2, static_cast<int>(bar.height() / (metrics.height() * 1.6)));
    const double step = niceStep((hi - lo) / fit);
    const int x = labelX();
    // Counted in whole steps so that the labels do not drift with rounding.
    for (double i = std::ceil(lo / step); i * step <= hi + 1e-9; i += 1.0) {
        const double d = i * step;
        const double y = yOfDisparity(d);
        painter.setPen(colours.tick);
        painter.drawLine(QPointF(bar.right() + 1.0, y), QPointF(bar.right() + 5.0, y));
        const QRectF box(x, y - metrics.height() / 2.0, width() - x, metrics.height());
        painter.drawText(box, Qt::AlignLeft | Qt::AlignVCenter, tickLabel(d));
    }

    // T: a light line with a dark edge reads on every colour of the scale.
    if (m_threshold >= lo && m_threshold <= hi) {
        const double y = yOfDisparity(m_threshold);
        QPen edge(QColor(0, 0, 0), 3.0);
        edge.setCosmetic(true);
        painter.setPen(edge);
        painter.drawLine(QPointF(bar.left() - 3.0, y), QPointF(bar.right() + 3.0, y));
        QPen line(QColor(255, 255, 255), 1.0);
        line.setCosmetic(true);
        painter.setPen(line);
        painter.drawLine(QPointF(bar.left() - 3.0, y), QPointF(bar.right() + 3.0, y));
        painter.setPen(colours.text);
        const QRectF box(0, y - metrics.height() / 2.0, bar.left() - 4.0, metrics.height());
        painter.drawText(box, Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("T"));
    }

    const QRectF swatch = invalidSwatchRect();
    painter.fillRect(swatch, DisparityColorizer::invalidColor());
    colours.drawFrame(painter, swatch);
    painter.setPen(colours.text);
    painter.drawText(QRectF(x, swatch.top(), width() - x, swatch.height()), Qt::AlignLeft | Qt::AlignVCenter,
                     tr("no match"));
}

} // namespace stereoavoid
