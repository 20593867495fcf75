#include "ui/DisparityView.h"

#include "ui/DirectionStyle.h"

#include <QPainter>
#include <QPaintEvent>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

DisparityView::DisparityView(QWidget *parent)
    : QWidget(parent)
{
    setMinimumSize(240, 180);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void DisparityView::setFrame(const QImage &image, const FrameReport &report)
{
    m_image = image;
    m_report = report;
    update();
}

void DisparityView::setAboveMask(const QImage &mask)
{
    m_aboveTint = QImage();
    if (!mask.isNull()) {
        m_aboveTint = QImage(mask.size(), QImage::Format_ARGB32_Premultiplied);
        m_aboveTint.fill(QColor(255, 0, 255));
        QPainter p(&m_aboveTint);
        p.setCompositionMode(QPainter::CompositionMode_DestinationIn);
        p.drawImage(0, 0, mask);
    }
    update();
}

QSize DisparityView::sizeHint() const
{
    return m_image.isNull() ? QSize(640, 480) : m_image.size();
}

QTransform DisparityView::imageToWidget() const
{
    if (m_image.isNull())
        return {};
    const double scale = std::min(width() / double(m_image.width()), height() / double(m_image.height()));
    const double dx = (width() - scale * m_image.width()) / 2.0;
    const double dy = (height() - scale * m_image.height()) / 2.0;
    return QTransform(scale, 0, 0, scale, dx, dy);
}

void DisparityView::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.fillRect(rect(), palette().color(QPalette::Window).darker(150));
    if (m_image.isNull())
        return;

    const QTransform transform = imageToWidget();
    painter.setTransform(transform);
    painter.drawImage(0, 0, m_image);
    if (!m_aboveTint.isNull()) {
        painter.setOpacity(0.55);
        painter.drawImage(0, 0, m_aboveTint);
        painter.setOpacity(1.0);
    }
    if (!m_report)
        return;

    const FrameStats &stats = m_report->decision.stats;
    const int top = stats.rows.top;
    const int bottom = stats.rows.bottom;

    // Outside the band: dimmed.
    painter.fillRect(QRectF(0, 0, m_image.width(), top), QColor(0, 0, 0, 140));
    painter.fillRect(QRectF(0, bottom, m_image.width(), m_image.height() - bottom), QColor(0, 0, 0, 140));

    // Blind band: hatched.
    int blindColumns = 0;
    for (const WindowStats &w : stats.windows)
        blindColumns += static_cast<int>(stats.rows.count() > 0 ? w.blind / stats.rows.count() : 0);
    if (blindColumns > 0) {
        QBrush hatch(QColor(255, 255, 255, 110), Qt::BDiagPattern);
        hatch.setTransform(transform.inverted());
        painter.fillRect(QRectF(0, top, blindColumns, bottom - top), hatch);
    }

    const Direction suggestion = m_report->decision.suggestion;
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = stats.windows[k];
        const bool chosen = directionOfWindowIndex(k) == suggestion;
        QPen pen(chosen ? directionColor(suggestion) : QColor(255, 255, 255, 200), chosen ? 3.0 : 1.5);
        pen.setCosmetic(true);
        painter.setPen(pen);
        painter.setBrush(Qt::NoBrush);
        painter.drawRect(QRectF(w.x + 0.5, top + 0.5, w.width - 1.0, bottom - top - 1.0));
    }

    // Labels in widget pixels so that text keeps its size at any zoom.
    painter.resetTransform();
    QFont font = painter.font();
    font.setBold(true);
    painter.setFont(font);
    const QFontMetrics metrics(font);
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = stats.windows[k];
        const WindowSummary &s = m_report->decision.summaries[k];
        const QRectF box = transform.mapRect(QRectF(w.x, top, w.width, bottom - top));
        const QString mean = std::isfinite(s.mean) ? QString::number(s.mean, 'f', 1) : QStringLiteral("n/a");
        const QString label = QStringLiteral("%1\nmean %2 px\n> T: %3 (%4 %)")
                                  .arg(QString::fromLatin1(windowName(k).data()), mean)
                                  .arg(w.above)
                                  .arg(100.0 * s.fraction, 0, 'f', 1);
        const QRectF textBox(box.left() + 6, box.top() + 6, box.width() - 12, metrics.height() * 3 + 4);
        painter.fillRect(textBox.adjusted(-3, -2, 3, 2), QColor(0, 0, 0, 150));
        painter.setPen(Qt::white);
        painter.drawText(textBox, Qt::AlignLeft | Qt::AlignTop, label);
    }
}

} // namespace stereoavoid
