#include "ui/WindowStyle.h"

#include "ui/DirectionStyle.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

QColor unknownWindowColor() { return unknownColor(); }

void paintUnknownWindow(QPainter &painter, const QRectF &area, const QRectF &outline)
{
    painter.save();
    painter.fillRect(area, QColor(60, 60, 60, 110)); // what shows under it was not matched
    QBrush hatch(QColor(170, 170, 170, 170), Qt::DiagCrossPattern);
    hatch.setTransform(painter.worldTransform().inverted());
    painter.fillRect(area, hatch);
    // Light dashes on a dark line: dashed on a bright image and on a dark one, and never the
    // solid white of a known window.
    painter.setBrush(Qt::NoBrush);
    QPen under(QColor(50, 50, 50), 2.0);
    under.setCosmetic(true);
    painter.setPen(under);
    painter.drawRect(outline);
    QPen dashes(unknownWindowColor(), 2.0, Qt::DashLine);
    dashes.setCosmetic(true);
    painter.setPen(dashes);
    painter.drawRect(outline);
    painter.restore();
}

QString knownShareText(double known)
{
    // The epsilon keeps 0.29 from printing as 28 %.
    const double percent = std::floor(100.0 * known + 1e-9);
    return QStringLiteral("%1 %").arg(std::clamp(percent, 0.0, 100.0), 0, 'f', 0);
}

} // namespace stereoavoid
