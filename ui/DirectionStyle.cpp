#include "ui/DirectionStyle.h"

#include "core/decision/WindowStats.h"

namespace stereoavoid {

namespace {

// Okabe & Ito, "Color Universal Design" (2002). Left and right sit on the blue-yellow axis, which
// red-green deficiencies keep; forward's bluish green and stop's vermillion differ in lightness too.
const QColor kForward(0, 158, 115);      // bluish green
const QColor kLeft(0, 114, 178);         // blue
const QColor kRight(240, 228, 66);       // yellow
const QColor kRotate(204, 121, 167);     // reddish purple
const QColor kStop(213, 94, 0);          // vermillion
const QColor kUnknown(170, 170, 170);    // grey, always with a hatch or dashes: darker than a known
                                         // window's white outline on any image

} // namespace

QColor directionColor(Direction direction)
{
    switch (direction) {
    case Direction::Forward: return kForward;
    case Direction::Left: return kLeft;
    case Direction::Right: return kRight;
    case Direction::Rotate: return kRotate;
    case Direction::Stop: return kStop;
    }
    return kUnknown;
}

QColor unknownColor() { return kUnknown; }

QColor alarmColor() { return kStop; }

QString directionSymbol(Direction direction)
{
    switch (direction) {
    case Direction::Forward: return QStringLiteral("\u2191");
    case Direction::Left: return QStringLiteral("\u2190");
    case Direction::Right: return QStringLiteral("\u2192");
    case Direction::Rotate: return QStringLiteral("\u21BB");
    case Direction::Stop: return QStringLiteral("\u25A0");
    }
    return {};
}

QString directionLabel(Direction direction)
{
    switch (direction) {
    case Direction::Forward: return QStringLiteral("FORWARD");
    case Direction::Left: return QStringLiteral("LEFT");
    case Direction::Right: return QStringLiteral("RIGHT");
    case Direction::Rotate: return QStringLiteral("TURN AROUND");
    case Direction::Stop: return QStringLiteral("STOP");
    }
    return {};
}

Direction directionOfWindowIndex(int window)
{
    switch (window) {
    case LeftWindow: return Direction::Left;
    case RightWindow: return Direction::Right;
    default: return Direction::Forward;
    }
}

} // namespace stereoavoid
