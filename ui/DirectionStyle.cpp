#include "ui/DirectionStyle.h"

#include "core/decision/WindowStats.h"

namespace stereoavoid {

QColor directionColor(Direction direction)
{
    switch (direction) {
    case Direction::Forward: return QColor(46, 180, 90);
    case Direction::Left:
    case Direction::Right: return QColor(240, 170, 30);
    case Direction::Rotate: return QColor(220, 50, 50);
    case Direction::Stop: return QColor(150, 40, 170);
    }
    return Qt::gray;
}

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
