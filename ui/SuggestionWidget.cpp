#include "ui/SuggestionWidget.h"

#include "ui/DirectionStyle.h"

#include <QPainter>
#include <QPainterPath>

#include <array>
#include <cmath>
#include <numbers>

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

void paintStopSymbol(QPainter &painter, const QRectF &box)
{
    const double side = std::min(box.width(), box.height());
    const QPointF c = box.center();
    const double r = side * 0.48;
    QPolygonF octagon;
    for (int i = 0; i < 8; ++i) {
        const double a = (22.5 + 45.0 * i) * std::numbers::pi / 180.0;
        octagon << QPointF(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
    }
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(Qt::white, side * 0.03));
    painter.setBrush(stopSignColor());
    painter.drawPolygon(octagon);
    QFont font = painter.font();
    font.setBold(true);
    font.setPixelSize(std::max(1, int(side * 0.26)));
    painter.setFont(font);
    painter.setPen(Qt::white);
    painter.drawText(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), Qt::AlignCenter, QStringLiteral("STOP"));
    painter.restore();
}

QColor stopSignColor() { return directionColor(Direction::Stop); }

QString decidedStopReason() { return QObject::tr("nothing is known in any window"); }

QString operatorStopReason() { return QObject::tr("operator STOP"); }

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

void SuggestionWidget::setTeleopState(const TeleopState &state)
{
    m_teleop = state;
    update();
}

Direction SuggestionWidget::shownSuggestion() const
{
    return m_teleop.held.value_or(suggestion());
}

bool SuggestionWidget::showsStopSign() const
{
    return m_teleop.stopping() || (m_available && shownSuggestion() == Direction::Stop);
}

QString SuggestionWidget::caption() const
{
    if (m_teleop.operatorStop)
        return tr("STOP: %1").arg(operatorStopReason()); // the operator's wins over the watchdog's
    if (m_teleop.stopped)
        return tr("STOP: %1").arg(m_teleop.reason);
    if (!m_available)
        return m_why;
    const Direction shown = shownSuggestion();
    if (shown == Direction::Stop && suggestion() == Direction::Stop)
        return tr("STOP: %1").arg(decidedStopReason());
    if (shown != suggestion())
        return tr("%1 (held; now %2)").arg(directionLabel(shown), directionLabel(suggestion()).toLower());
    return directionLabel(shown);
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

    const Direction d = shownSuggestion();
    QColor color = m_available ? directionColor(d) : palette().color(QPalette::Disabled, QPalette::WindowText);
    if (showsStopSign()) {
        color = stopSignColor();
        paintStopSymbol(painter, symbolBox);
    } else if (m_available) {
        paintDirectionSymbol(painter, symbolBox, d, color);
    }

    font.setBold(true);
    const QString words = caption();
    // Long captions (a hold, a stop with its reason) shrink to fit the width.
    const double scale = words.size() > 16 ? 1.1 : 1.6;
    font.setPointSizeF(font.pointSizeF() * scale);
    painter.setFont(font);
    const QColor background = palette().color(QPalette::Window);
    painter.setPen(m_available ? readableOn(color, background, 3.0) : color);
    painter.drawText(labelBox, Qt::AlignCenter | Qt::TextWordWrap, painter.fontMetrics().elidedText(words, Qt::ElideRight, int(labelBox.width() * 2 - 8)));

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
        painter.setPen(m_available ? readableOn(directionColor(outcome), background, 4.5)
                                   : palette().color(QPalette::Disabled, QPalette::WindowText));
        const QString text = QStringLiteral("%1 %2").arg(QLatin1String(methods[i].second),
                                                         m_available ? directionSymbol(outcome) : QStringLiteral("-"));
        painter.drawText(box, Qt::AlignCenter, text);
    }
}

} // namespace stereoavoid
