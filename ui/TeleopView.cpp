#include "ui/TeleopView.h"

#include "ui/DirectionStyle.h"
#include "ui/OperatorKeys.h"
#include "ui/StopButton.h"
#include "ui/SuggestionWidget.h"
#include "ui/WindowStyle.h"

#include <QFontMetricsF>
#include <QKeyEvent>
#include <QPainter>
#include <QPushButton>
#include <QShortcut>

#include <algorithm>

namespace stereoavoid {

namespace {

const QColor kBackground(12, 12, 12);
const QColor kDim(150, 150, 150);

QFont sizedFont(const QFont &base, double pixels, bool bold)
{
    QFont f = base;
    f.setPixelSize(std::max(8, int(pixels)));
    f.setBold(bold);
    return f;
}

} // namespace

TeleopView::TeleopView(QWidget *parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("teleopView"));
    setWindowTitle(tr("StereoAvoid: teleoperation"));
    setAttribute(Qt::WA_OpaquePaintEvent);
    setFocusPolicy(Qt::StrongFocus);

    m_stop = new StopButton(this);
    m_stop->setObjectName(QStringLiteral("teleopStopButton"));
    m_stop->setTextPixels(26);
    connect(m_stop, &StopButton::stopRequested, this, &TeleopView::stopRequested);
    connect(m_stop, &StopButton::releaseRequested, this, &TeleopView::releaseRequested);

    const QString leaveKey = OperatorKeys::text(OperatorKeys::teleopView());
    m_leave = new QPushButton(tr("Leave (%1)").arg(leaveKey), this);
    m_leave->setObjectName(QStringLiteral("leaveTeleopView"));
    m_leave->setFocusPolicy(Qt::NoFocus);
    m_leave->setToolTip(tr("Back to the operator window (%1); Esc is STOP here, it does not leave").arg(leaveKey));
    m_leave->setStyleSheet(QStringLiteral("QPushButton { background: #303030; color: #e0e0e0; border: 1px solid #808080;"
                                          " border-radius: 4px; padding: 6px 16px; font-size: 16px; }"));
    connect(m_leave, &QPushButton::clicked, this, &QWidget::close);
    auto *leave = new QShortcut(OperatorKeys::teleopView(), this);
    connect(leave, &QShortcut::activated, this, &QWidget::close);
}

TeleopView::Layout TeleopView::layoutFor(const QRectF &area) const
{
    // The image takes the room the suggestion leaves: a column beside it on a wide screen, a
    // band under it on a tall one. The column ends in the STOP button; Leave sits above it.
    Layout l;
    const bool wide = area.width() > 1.2 * area.height();
    const QRectF side = wide ? QRectF(area.right() - 0.3 * area.width(), area.top(), 0.3 * area.width(), area.height())
                             : QRectF(area.left(), area.bottom() - 0.34 * area.height(), area.width(), 0.34 * area.height());
    const double distanceHeight = std::max(28.0, area.height() * 0.08);
    QRectF imageArea = wide ? QRectF(area.left(), area.top(), side.left() - area.left(), area.height())
                            : QRectF(area.left(), area.top(), area.width(), side.top() - area.top());
    l.distanceBox = QRectF(imageArea.left(), imageArea.bottom() - distanceHeight, imageArea.width(), distanceHeight);
    imageArea.setBottom(l.distanceBox.top());
    l.imageArea = imageArea.adjusted(12, 12, -12, -6);

    const QRectF inner = side.adjusted(16, 12, -16, -12);
    const QSizeF leave = m_leave->sizeHint();
    l.leave = QRectF(inner.right() - leave.width(), inner.top(), leave.width(), leave.height());
    const double stopHeight = std::clamp(area.height() * 0.11, 56.0, 140.0);
    const double stopWidth = std::min(inner.width(), std::max(m_stop->sizeHint().width() + 0.0, inner.width() * 0.9));
    l.stop = QRectF(inner.center().x() - stopWidth / 2, inner.bottom() - stopHeight, stopWidth, stopHeight);
    l.column = QRectF(inner.left(), l.leave.bottom() + 4, inner.width(), l.stop.top() - 8 - (l.leave.bottom() + 4));
    return l;
}

void TeleopView::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    const Layout l = layoutFor(rect());
    // The words as large as the button allows: the longer latched ones must fit its width too.
    QFont probe = m_stop->font();
    probe.setBold(true);
    probe.setPixelSize(100);
    const double widest = QFontMetricsF(probe).horizontalAdvance(StopButton::latchedText()) / 100.0;
    m_stop->setTextPixels(int(std::min(l.stop.height() * 0.36, (l.stop.width() - 48) / widest)));
    m_stop->setGeometry(l.stop.toAlignedRect());
    m_leave->setGeometry(l.leave.toAlignedRect());
}

void TeleopView::closeEvent(QCloseEvent *event)
{
    QWidget::closeEvent(event);
    emit closed();
}

void TeleopView::setFrame(const QImage &reference, const FrameReport &report)
{
    m_reference = reference;
    m_report = report;
    update();
}

void TeleopView::setNearestObstacle(std::optional<double> disparity, std::optional<double> metres)
{
    m_nearestDisparity = disparity;
    m_nearestMetres = metres;
    update();
}

void TeleopView::setTeleopState(const TeleopState &state)
{
    m_teleop = state;
    m_stop->setLatched(state.operatorStop);
    update();
}

void TeleopView::setStatusLine(const QString &text)
{
    m_status = text;
    update();
}

void TeleopView::clear(const QString &why)
{
    m_reference = {};
    m_report.reset();
    m_nearestDisparity.reset();
    m_nearestMetres.reset();
    m_why = why;
    update();
}

std::optional<Direction> TeleopView::shownDirection() const
{
    if (m_teleop.stopping())
        return Direction::Stop;
    if (m_teleop.held)
        return m_teleop.held;
    if (m_report)
        return m_report->decision.suggestion;
    return std::nullopt;
}

QString TeleopView::suggestionText() const
{
    const std::optional<Direction> shown = shownDirection();
    return shown ? directionLabel(*shown) : m_why;
}

QString TeleopView::stopReason() const
{
    if (m_teleop.operatorStop)
        return operatorStopReason();
    if (m_teleop.stopped)
        return m_teleop.reason;
    if (shownDirection() != Direction::Stop)
        return {};
    // A held stop whose raw suggestion has moved on says so in the details instead.
    const std::optional<Direction> raw = m_teleop.raw ? m_teleop.raw
                                         : m_report ? std::optional<Direction>(m_report->decision.suggestion)
                                                    : std::nullopt;
    return raw == Direction::Stop ? decidedStopReason() : QString();
}

QString TeleopView::distanceText() const
{
    if (!m_report)
        return {};
    if (!m_nearestDisparity)
        return tr("Centre window: too little matched to tell");
    if (*m_nearestDisparity <= 0.0)
        return tr("Centre window: clear (disparity 0)");
    if (m_nearestMetres)
        return tr("Nearest in the centre window: %1 m").arg(*m_nearestMetres, 0, 'f', *m_nearestMetres < 10.0 ? 2 : 1);
    return tr("Nearest in the centre window: disparity %1 px (no calibration for metres)").arg(*m_nearestDisparity, 0, 'f', 0);
}

bool TeleopView::obstacleAhead() const
{
    return m_report && m_nearestDisparity && *m_nearestDisparity > m_report->parameters.threshold;
}

void TeleopView::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.fillRect(rect(), kBackground);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::SmoothPixmapTransform);

    const QRectF area = rect();
    const Layout layout = layoutFor(area);
    const QRectF &imageArea = layout.imageArea;
    const QRectF &distanceBox = layout.distanceBox;

    if (!m_reference.isNull() && m_report) {
        const QSizeF fitted = QSizeF(m_reference.size()).scaled(imageArea.size(), Qt::KeepAspectRatio);
        const QRectF target(imageArea.center().x() - fitted.width() / 2, imageArea.center().y() - fitted.height() / 2,
                            fitted.width(), fitted.height());
        painter.drawImage(target, m_reference);
        const double sx = target.width() / m_reference.width();
        const double sy = target.height() / m_reference.height();
        // Outside the statistics band, dimmed; the windows outlined, the centre one in the
        // colour of what is ahead.
        const FrameStats &stats = m_report->decision.stats;
        const double top = target.top() + stats.rows.top * sy;
        const double bottom = target.top() + stats.rows.bottom * sy;
        painter.fillRect(QRectF(target.left(), target.top(), target.width(), top - target.top()), QColor(0, 0, 0, 120));
        painter.fillRect(QRectF(target.left(), bottom, target.width(), target.bottom() - bottom), QColor(0, 0, 0, 120));
        for (int k = 0; k < kWindowCount; ++k) {
            const WindowStats &w = stats.windows[static_cast<std::size_t>(k)];
            const QRectF box(target.left() + w.x * sx, top, w.width * sx, bottom - top);
            if (m_report->decision.summaries[static_cast<std::size_t>(k)].unknown) {
                // Not seen: neither green nor the alarm, whatever the nearest obstacle says.
                paintUnknownWindow(painter, box, box.adjusted(1.5, 1.5, -1.5, -1.5));
                continue;
            }
            const bool centre = k == CenterWindow;
            const QColor colour = centre ? (obstacleAhead() ? alarmColor() : directionColor(Direction::Forward)) : QColor(255, 255, 255, 110);
            painter.setPen(QPen(colour, centre ? 3.0 : 1.5));
            painter.setBrush(Qt::NoBrush);
            painter.drawRect(box.adjusted(1.5, 1.5, -1.5, -1.5));
        }
    } else {
        painter.setPen(kDim);
        painter.setFont(sizedFont(font(), area.height() * 0.04, false));
        painter.drawText(imageArea, Qt::AlignCenter, m_why);
    }

    const QString distance = distanceText();
    QFont distanceFont = sizedFont(font(), distanceBox.height() * 0.6, true);
    while (distanceFont.pixelSize() > 10 && QFontMetricsF(distanceFont).horizontalAdvance(distance) > distanceBox.width() - 16)
        distanceFont.setPixelSize(distanceFont.pixelSize() * 9 / 10);
    painter.setFont(distanceFont);
    painter.setPen(obstacleAhead() ? alarmColor() : QColor(235, 235, 235));
    painter.drawText(distanceBox, Qt::AlignCenter, distance);

    // The suggestion: the symbol, its words, then what a hold keeps back and the details.
    const QRectF &column = layout.column;
    const double captionHeight = column.height() * 0.14;
    const double detailsHeight = column.height() * 0.22;
    const QRectF symbolBox(column.left(), column.top(), column.width(), column.height() - captionHeight - detailsHeight);
    const QRectF captionBox(column.left(), symbolBox.bottom(), column.width(), captionHeight);
    const QRectF detailsBox(column.left(), captionBox.bottom(), column.width(), detailsHeight);
    const std::optional<Direction> shown = shownDirection();
    QColor colour = kDim;
    if (shown == Direction::Stop) {
        paintStopSymbol(painter, symbolBox); // the one stop sign, whoever stops
        colour = alarmColor();
    } else if (shown) {
        colour = directionColor(*shown);
        paintDirectionSymbol(painter, symbolBox, *shown, colour);
    }
    painter.setPen(readableOn(colour, kBackground, 3.0));
    painter.setFont(sizedFont(font(), captionHeight * 0.55, true));
    painter.drawText(captionBox, Qt::AlignCenter, shown ? suggestionText() : QString());

    QStringList details;
    if (const QString reason = stopReason(); !reason.isEmpty())
        details << reason;
    if (!m_teleop.stopping() && m_teleop.held && m_teleop.raw && *m_teleop.raw != *m_teleop.held)
        details << tr("now %1, held until it persists").arg(directionLabel(*m_teleop.raw).toLower());
    if (m_report)
        details << tr("%1 method, frame %2").arg(QLatin1String(toString(m_report->parameters.method).data()))
                       .arg(m_report->frame);
    if (!m_status.isEmpty())
        details << m_status;
    painter.setPen(kDim);
    painter.setFont(sizedFont(font(), std::min(detailsHeight / 5.0, column.width() / 22.0), false));
    painter.drawText(detailsBox, Qt::AlignHCenter | Qt::AlignTop | Qt::TextWordWrap, details.join(QLatin1Char('\n')));
}

void TeleopView::keyPressEvent(QKeyEvent *event)
{
    // Escape is the operator's STOP, never a way out. The window's shortcut takes it before it comes
    // here; this is for a view without one.
    if (event->key() == Qt::Key_Escape) {
        emit stopRequested();
        return;
    }
    if (event->key() == Qt::Key_F11) {
        if (isFullScreen())
            showNormal();
        else
            showFullScreen();
        return;
    }
    QWidget::keyPressEvent(event);
}

} // namespace stereoavoid
