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
QString directionSymbol(Direction direction); // an arrow, or the turn-around sign
QString directionLabel(Direction direction);  // "FORWARD", "TURN AROUND", ...
// The direction a window stands for: left, center (forward), right.
Direction directionOfWindowIndex(int window);

} // namespace stereoavoid
