#pragma once

#include "core/decision/Direction.h"

#include <QColor>
#include <QString>

namespace stereoavoid {

// How a direction looks everywhere in the interface: the arrow, the timeline, the overlays, the
// sweep plot and the teleoperation view take their colours from this one table, Okabe and Ito's
// palette, whose colours people with the common colour-vision deficiencies tell apart. Symbols and
// words carry the meaning as well, for whom no colour is enough.
QColor directionColor(Direction direction);
// A window nothing is known of (SPEC 4a): neither free nor blocked, so no direction's colour.
QColor unknownColor();
// An obstacle ahead, a blocked window: stop's colour, the one that says "not forward".
QColor alarmColor();
// WCAG's contrast ratio of two colours (1 to 21).
double contrastRatio(const QColor &a, const QColor &b);
// `colour` darkened (on a light background) or lightened (on a dark one) until text in it has
// `minContrast` against `background`: 3 for large bold text, 4.5 for body text (WCAG AA).
QColor readableOn(const QColor &colour, const QColor &background, double minContrast);
QString directionSymbol(Direction direction); // an arrow, or the turn-around sign
QString directionLabel(Direction direction);  // "FORWARD", "TURN AROUND", ...
// The direction a window stands for: left, center (forward), right.
Direction directionOfWindowIndex(int window);

} // namespace stereoavoid
