#pragma once

#include "core/decision/Direction.h"

#include <QColor>
#include <QString>

namespace stereoavoid {

// How a direction looks everywhere in the interface.
QColor directionColor(Direction direction);
QString directionSymbol(Direction direction); // an arrow, or the turn-around sign
QString directionLabel(Direction direction);  // "FORWARD", "TURN AROUND", ...
// The direction a window stands for: left, center (forward), right.
Direction directionOfWindowIndex(int window);

} // namespace stereoavoid
