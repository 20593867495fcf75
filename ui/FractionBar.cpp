#include "ui/FractionBar.h"

#include "ui/DirectionStyle.h"
#include "ui/WindowStyle.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

// Out-of-range and non-finite input is drawn at the nearest end rather than off the widget.
double clampUnit(double value) { return std::isfinite(value) ? std::clamp(value, 0.0, 1.0) : 1.0; }

} // namespace

FractionBar::FractionBar(QWidget *parent)
    : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

// The same green and red as the forward and turn-around suggestions, so the bar and the
// arrows speak one language.
QColor FractionBar::goColor() { return directionColor(Direction::Forward); }
QColor FractionBar::blockedColor() { return alarmColor(); }

void FractionBar::setValues(double fraction, double rate)
{
    if (fraction == m_fraction && rate == m_rate)
        return;
    m_fraction = fraction;
    m_rate = rate;
    update();
}

QRectF FractionBar::barRect() const
{
    // Inside a one-pixel frame.
    return QRectF(rect()).adjusted(1, 1, -1, -1);
}

QSize FractionBar::sizeHint() const
{
    const QFontMetrics metrics(font());
    return {std::max(120, metrics.horizontalAdvance(QStringLiteral("100.0 %")) * 2), std::max(18, metrics.height() + 4)};
}

QSize FractionBar::minimumSizeHint() const
{
    const QFontMetrics metrics(font());
    return {metrics.horizontalAdvance(QStringLiteral("100.0 %")) + 8, metrics.height() + 2};
}

void FractionBar::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    const QRectF bar = barRect();
    const QColor text = palette().color(QPalette::WindowText);

    painter.fillRect(rect(), palette().color(QPalette::Mid)); // the frame
    painter.fillRect(bar, palette().color(QPalette::Base));

    const bool known = std::isfinite(m_fraction);
    if (known) {
        QRectF filled = bar;
        filled.setWidth(bar.width() * clampUnit(m_fraction));
        // Disabled (the window is unknown, SPEC 4a): its fraction neither lets it go nor blocks it.
        painter.fillRect(filled, !isEnabled() ? unknownWindowColor() : blocked() ? blockedColor() : goColor());
    }

    // The mark at r, two pixels wide so that it stays visible on the fill.
    const double markX = bar.left() + bar.width() * clampUnit(m_rate);
    painter.fillRect(QRectF(std::round(markX) - 1.0, bar.top(), 2.0, bar.height()), text);

    const QString label = known ? QStringLiteral("%1 %").arg(100.0 * m_fraction, 0, 'f', 1)
                                : QStringLiteral("n/a");
    painter.setPen(text);
    painter.drawText(bar, Qt::AlignCenter, label);
}

} // namespace stereoavoid
