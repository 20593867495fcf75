#include "ui/WindowOverlayView.h"

#include "ui/DirectionStyle.h"
#include "ui/WindowStyle.h"

#include <QPainter>
#include <QMouseEvent>
#include <QPaintEvent>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace stereoavoid {

WindowOverlayView::WindowOverlayView(QWidget *parent)
    : QWidget(parent)
{
    setMinimumSize(200, 150);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setMouseTracking(true);
}

void WindowOverlayView::setTitle(const QString &title)
{
    m_title = title;
    update();
}

void WindowOverlayView::setShowStatistics(bool show)
{
    m_showStatistics = show;
    update();
}

void WindowOverlayView::setCursorPosition(QPoint imagePixel)
{
    if (imagePixel == m_cursor)
        return;
    m_cursor = imagePixel;
    update();
}

void WindowOverlayView::mouseMoveEvent(QMouseEvent *event)
{
    if (m_image.isNull())
        return;
    const QPointF p = imageToWidget().inverted().map(event->position());
    const QPoint pixel(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
    emit cursorMoved(QRect(QPoint(0, 0), m_mapSize).contains(pixel) ? pixel : QPoint(-1, -1));
}

void WindowOverlayView::leaveEvent(QEvent *)
{
    emit cursorMoved(QPoint(-1, -1));
}

void WindowOverlayView::setFrame(const QImage &image, const FrameReport &report)
{
    m_image = image;
    m_report = report;
    const FrameStats &stats = report.decision.stats;
    m_mapSize = stats.width > 0 && stats.height > 0 ? QSize(stats.width, stats.height) : image.size();
    update();
}

namespace {

// One colour where the mask is set, transparent elsewhere.
QImage tintOf(const QImage &mask, const QColor &colour)
{
    if (mask.isNull())
        return {};
    QImage tint(mask.size(), QImage::Format_ARGB32_Premultiplied);
    tint.fill(colour);
    QPainter p(&tint);
    p.setCompositionMode(QPainter::CompositionMode_DestinationIn);
    p.drawImage(0, 0, mask);
    return tint;
}

} // namespace

void WindowOverlayView::setAboveMask(const QImage &mask)
{
    m_aboveTint = tintOf(mask, QColor(255, 0, 255));
    update();
}

void WindowOverlayView::setFloorMask(const QImage &mask)
{
    m_floorTint = tintOf(mask, kFloorTint);
    update();
}

QSize WindowOverlayView::sizeHint() const
{
    return m_image.isNull() ? QSize(640, 480) : m_image.size();
}

QTransform WindowOverlayView::imageToWidget() const
{
    if (m_image.isNull())
        return {};
    const double scale = std::min(width() / double(m_mapSize.width()), height() / double(m_mapSize.height()));
    const double dx = (width() - scale * m_mapSize.width()) / 2.0;
    const double dy = (height() - scale * m_mapSize.height()) / 2.0;
    return QTransform(scale, 0, 0, scale, dx, dy);
}

void WindowOverlayView::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.fillRect(rect(), palette().color(QPalette::Window).darker(150));
    if (m_image.isNull())
        return;

    const QTransform transform = imageToWidget();
    painter.setTransform(transform);
    const QRectF map(QPointF(0, 0), QSizeF(m_mapSize));
    if (m_image.size() == m_mapSize) {
        painter.drawImage(0, 0, m_image);
    } else {
        // The full-size image under a smaller map: smooth, as it would be shown at this scale; a
        // small map itself (the disparity view) stays in whole pixels, one block each.
        painter.setRenderHint(QPainter::SmoothPixmapTransform, m_image.width() > m_mapSize.width());
        painter.drawImage(map, m_image);
        painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
    }
    if (!m_floorTint.isNull()) {
        // Pale and light: the floor is seen through it, and it never looks like an obstacle.
        painter.setOpacity(0.45);
        painter.drawImage(map, m_floorTint);
        painter.setOpacity(1.0);
    }
    if (!m_aboveTint.isNull()) {
        painter.setOpacity(0.55);
        painter.drawImage(map, m_aboveTint);
        painter.setOpacity(1.0);
    }
    if (m_cursor.x() >= 0) {
        QPen cross(QColor(255, 255, 255, 220), 1.0);
        cross.setCosmetic(true);
        painter.setPen(cross);
        painter.drawLine(QPointF(m_cursor.x() + 0.5, 0), QPointF(m_cursor.x() + 0.5, m_mapSize.height()));
        painter.drawLine(QPointF(0, m_cursor.y() + 0.5), QPointF(m_mapSize.width(), m_cursor.y() + 0.5));
    }
    if (!m_report) {
        painter.resetTransform();
        drawTitle(painter);
        return;
    }

    const FrameStats &stats = m_report->decision.stats;
    const int top = stats.rows.top;
    const int bottom = stats.rows.bottom;

    // Outside the band: dimmed.
    painter.fillRect(QRectF(0, 0, m_mapSize.width(), top), QColor(0, 0, 0, 140));
    painter.fillRect(QRectF(0, bottom, m_mapSize.width(), m_mapSize.height() - bottom), QColor(0, 0, 0, 140));

    // Blind band: hatched.
    const int blindColumns = stats.blindColumns;
    if (blindColumns > 0) {
        QBrush hatch(QColor(255, 255, 255, 110), Qt::BDiagPattern);
        hatch.setTransform(transform.inverted());
        painter.fillRect(QRectF(0, top, blindColumns, bottom - top), hatch);
    }

    drawWindows(painter);

    // Labels in widget pixels so that text keeps its size at any zoom.
    painter.resetTransform();
    drawTitle(painter);
    if (m_showStatistics)
        drawLabels(painter, transform);
}

void WindowOverlayView::drawWindows(QPainter &painter)
{
    const FrameStats &stats = m_report->decision.stats;
    const int top = stats.rows.top;
    const int bottom = stats.rows.bottom;
    const Direction suggestion = m_report->decision.suggestion;
    // Unknown first, the chosen one last: its thick outline stays whole where neighbours touch.
    // Stop and rotate choose no window; an unknown window is never chosen, whatever the report says.
    std::array<int, kWindowCount> order{LeftWindow, CenterWindow, RightWindow};
    const auto rank = [&](int k) {
        if (m_report->decision.summaries[k].unknown)
            return 0;
        return directionOfWindowIndex(k) == suggestion ? 2 : 1;
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) < rank(b); });
    for (int k : order) {
        const WindowStats &w = stats.windows[k];
        const QRectF outline(w.x + 0.5, top + 0.5, w.width - 1.0, bottom - top - 1.0);
        painter.setBrush(Qt::NoBrush);
        if (rank(k) == 0) {
            paintUnknownWindow(painter, QRectF(w.x, top, w.width, bottom - top), outline);
            continue;
        }
        const bool chosen = rank(k) == 2;
        QPen pen(chosen ? directionColor(suggestion) : QColor(255, 255, 255, 200), chosen ? 3.0 : 1.5);
        pen.setCosmetic(true);
        painter.setPen(pen);
        painter.drawRect(outline);
    }
}

QStringList WindowOverlayView::windowLabel(int window) const
{
    if (!m_report || window < 0 || window >= kWindowCount)
        return {};
    const WindowSummary &s = m_report->decision.summaries[window];
    const QString name = QString::fromLatin1(windowName(window).data());
    const QString above = QStringLiteral("> T %1 %").arg(100.0 * s.fraction, 0, 'f', 1);
    if (s.unknown)
        return {name + QStringLiteral("  unknown (q ") + knownShareText(s.known) + QLatin1Char(')'), above};
    // An infinite mean (policy exclude, nothing valid) is not "unknown" in the sense of SPEC 4a.
    const QString mean = std::isfinite(s.mean) ? QString::number(s.mean, 'f', 1) + QStringLiteral(" px")
                                               : QStringLiteral("none valid");
    return {name + QStringLiteral("  ") + mean, above};
}

void WindowOverlayView::drawLabels(QPainter &painter, const QTransform &transform)
{
    const FrameStats &stats = m_report->decision.stats;
    QFont font = painter.font();
    font.setBold(true);
    painter.setFont(font);
    const QFontMetrics metrics(font);
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = stats.windows[k];
        const WindowSummary &s = m_report->decision.summaries[k];
        const QRectF box = transform.mapRect(QRectF(w.x, stats.rows.top, w.width, stats.rows.count()));
        // Two short lines that fit a narrow window; an unknown one falls back to fewer words,
        // since the hatch alone does not say how little was matched.
        std::vector<QStringList> candidates{windowLabel(k)};
        if (s.unknown)
            candidates.push_back({QStringLiteral("unknown"), QStringLiteral("q ") + knownShareText(s.known)});
        for (const QStringList &lines : candidates) {
            double textWidth = 0.0;
            for (const QString &line : lines)
                textWidth = std::max<double>(textWidth, metrics.horizontalAdvance(line));
            if (textWidth + 12 > box.width())
                continue; // too small to be read: the statistics panel has the numbers
            const QRectF textBox(box.left() + 6, box.top() + 6, textWidth + 2, metrics.height() * double(lines.size()) + 2);
            painter.fillRect(textBox.adjusted(-3, -2, 3, 2), QColor(0, 0, 0, 150));
            painter.setPen(s.unknown ? unknownWindowColor().lighter(125) : QColor(Qt::white));
            painter.drawText(textBox, Qt::AlignLeft | Qt::AlignTop, lines.join(QLatin1Char('\n')));
            break;
        }
    }
}

void WindowOverlayView::drawTitle(QPainter &painter)
{
    if (m_title.isEmpty())
        return;
    const QFontMetrics metrics(painter.font());
    const QRect box(4, height() - metrics.height() - 8, metrics.horizontalAdvance(m_title) + 12, metrics.height() + 4);
    painter.fillRect(box, QColor(0, 0, 0, 160));
    painter.setPen(Qt::white);
    painter.drawText(box, Qt::AlignCenter, m_title);
}

} // namespace stereoavoid
