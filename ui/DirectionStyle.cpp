#include "ui/DirectionStyle.h"

#include "core/decision/WindowStats.h"

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

// Okabe & Ito, "Color Universal Design" (2002). Left and right are blue and orange, which the
// red-green deficiencies keep apart; forward's bluish green and stop's vermillion differ in
// lightness too. Their yellow would be the farthest from stop but cannot be read on a light theme.
const QColor kForward(0, 158, 115);      // bluish green
const QColor kLeft(0, 114, 178);         // blue
const QColor kRight(230, 159, 0);        // orange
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

double contrastRatio(const QColor &a, const QColor &b)
{
    const auto luminance = [](const QColor &c) {
        const auto linear = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
        return 0.2126 * linear(c.redF()) + 0.7152 * linear(c.greenF()) + 0.0722 * linear(c.blueF());
    };
    const double la = luminance(a), lb = luminance(b);
    return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

QColor readableOn(const QColor &colour, const QColor &background, double minContrast)
{
    // Toward black on a light background, toward white on a dark one: the hue stays.
    const QColor target = background.lightnessF() > 0.5 ? QColor(Qt::black) : QColor(Qt::white);
    QColor shade = colour;
    for (int step = 1; step <= 20 && contrastRatio(shade, background) < minContrast; ++step) {
        const double t = step / 20.0;
        shade = QColor::fromRgbF(float(colour.redF() * (1 - t) + target.redF() * t),
                                 float(colour.greenF() * (1 - t) + target.greenF() * t),
                                 float(colour.blueF() * (1 - t) + target.blueF() * t));
    }
    return shade;
}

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
