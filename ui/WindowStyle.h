#pragma once

#include <QColor>
#include <QString>

class QPainter;
class QRectF;

namespace stereoavoid {

// How a window the matcher could not see (SPEC 4a: unknown) looks everywhere in the interface:
// grey and hatched, never in a direction's colour, so that it reads neither as free nor as blocked.
QColor unknownWindowColor();

// A veil and a cross-hatch over `area`, and a dashed outline on `outline`, in the painter's
// coordinates; the pattern and the pens keep their size in device pixels at any zoom.
void paintUnknownWindow(QPainter &painter, const QRectF &area, const QRectF &outline);

// Floor pixels (SPEC 4b) in both views: a pale green, far from the magenta of pixels above T.
inline const QColor kFloorTint{190, 235, 170};

// q in whole percent, rounded down: an unknown window never reads as reaching min-known.
QString knownShareText(double known);

} // namespace stereoavoid
