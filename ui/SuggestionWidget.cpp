#include "ui/SuggestionWidget.h"

#include "ui/DirectionStyle.h"

#include <QPainter>
#include <QPainterPath>

#include <array>
#include <cmath>

namespace stereoavoid {

namespace {

QPainterPath arrowUp(const QRectF &b)
{
    const double w = b.width(), h = b.height();
    QPainterPath path;
    path.moveTo(b.center().x(), b.top());
    path.lineTo(b.right(), b.top() + 0.45 * h);
    path.lineTo(b.left() + 0.68 * w, b.top() + 0.45 * h);
    path.lineTo(b.left() + 0.68 * w, b.bottom());
    path.lineTo(b.left() + 0.32 * w, b.bottom());
    path.lineTo(b.left() + 0.32 * w, b.top() + 0.45 * h);
    path.lineTo(b.left(), b.top() + 0.45 * h);
    path.closeSubpath();
    return path;
}

} // namespace

void paintDirectionSymbol(QPainter &painter, const QRectF &box, Direction direction, const QColor &color)
{
    const double side = std::min(box.width(), box.height());
    const QRectF square(box.center().x() - side / 2, box.center().y() - side / 2, side, side);
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    if (direction == Direction::Rotate) {
        // A three-quarter circle with an arrowhead: turn around.
        const QRectF ring = square.adjusted(side * 0.12, side * 0.12, -side * 0.12, -side * 0.12);
        QPen pen(color, side * 0.14, Qt::SolidLine, Qt::FlatCap);
        painter.setPen(pen);
        painter.setBrush(Qt::NoBrush);
        painter.drawArc(ring, 90 * 16, -270 * 16);
        const QPointF tip(ring.center().x() - ring.width() / 2, ring.center().y());
        QPainterPath head;
        head.moveTo(tip + QPointF(-side * 0.17, -side * 0.02));
        head.lineTo(tip + QPointF(side * 0.17, -side * 0.02));
        head.lineTo(tip + QPointF(0, side * 0.2));
        head.closeSubpath();
        painter.setPen(Qt::NoPen);
        painter.setBrush(color);
        painter.drawPath(head);
    } else {
        const double angle = direction == Direction::Left ? -90.0 : direction == Direction::Right ? 90.0 : 0.0;
        painter.translate(square.center());
        painter.rotate(angle);
        painter.translate(-square.center());
        painter.setPen(Qt::NoPen);
        painter.setBrush(color);
        painter.drawPath(arrowUp(square.adjusted(side * 0.1, side * 0.05, -side * 0.1, -side * 0.05)));
    }
    painter.restore();
}

SuggestionWidget::SuggestionWidget(QWidget *parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("suggestion"));
}

void SuggestionWidget::setDecisions(const Decisions &decisions, DecisionMethod selected)
{
    m_decisions = decisions;
    m_selected = selected;
    m_available = true;
    update();
}

void SuggestionWidget::setUnavailable(const QString &why)
{
    m_available = false;
    m_why = why;
    update();
}

void SuggestionWidget::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.setRenderHint(QPainter::TextAntialiasing);
    const QRectF area = rect();
    QFont font = painter.font();
    const QFontMetrics normal(font);
    const double rowHeight = normal.height() * 1.6;
    const QRectF methodsBox(area.left(), area.bottom() - rowHeight, area.width(), rowHeight);
    const double labelHeight = normal.height() * 1.8;
    const QRectF labelBox(area.left(), methodsBox.top() - labelHeight, area.width(), labelHeight);
    const QRectF symbolBox = QRectF(area.left(), area.top(), area.width(), labelBox.top() - area.top()).adjusted(8, 8, -8, -4);

    const Direction d = suggestion();
    const QColor color = m_available ? directionColor(d) : palette().color(QPalette::Disabled, QPalette::WindowText);
    if (m_available)
        paintDirectionSymbol(painter, symbolBox, d, color);

    font.setBold(true);
    font.setPointSizeF(font.pointSizeF() * 1.6);
    painter.setFont(font);
    painter.setPen(color);
    painter.drawText(labelBox, Qt::AlignCenter, m_available ? directionLabel(d) : m_why);

    // Every method's outcome, the selected one framed.
    font = this->font();
    painter.setFont(font);
    const std::array<std::pair<DecisionMethod, const char *>, 3> methods{
        {{DecisionMethod::Mean, "mean"}, {DecisionMethod::Threshold, "threshold"}, {DecisionMethod::Multi, "multi"}}};
    const double cell = methodsBox.width() / 3.0;
    for (std::size_t i = 0; i < methods.size(); ++i) {
        const QRectF box(methodsBox.left() + double(i) * cell + 2, methodsBox.top() + 2, cell - 4, methodsBox.height() - 4);
        const Direction outcome = m_decisions.of(methods[i].first);
        const bool selected = methods[i].first == m_selected;
        if (selected) {
            painter.setPen(QPen(palette().color(QPalette::Highlight), 2));
            painter.setBrush(Qt::NoBrush);
            painter.drawRoundedRect(box, 4, 4);
        }
        painter.setPen(m_available ? directionColor(outcome) : palette().color(QPalette::Disabled, QPalette::WindowText));
        const QString text = QStringLiteral("%1 %2").arg(QLatin1String(methods[i].second),
                                                         m_available ? directionSymbol(outcome) : QStringLiteral("-"));
        painter.drawText(box, Qt::AlignCenter, text);
    }
}

} // namespace stereoavoid
