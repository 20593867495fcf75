#include "core/decision/Direction.h"

#include "core/base/EnumNames.h"

namespace stereoavoid {

namespace {

constexpr EnumNameTable<Direction, kDirectionCount> kDirections{{
    {Direction::Forward, "forward"},
    {Direction::Left, "left"},
    {Direction::Right, "right"},
    {Direction::Rotate, "rotate"},
    {Direction::Stop, "stop"},
}};

} // namespace

std::string_view toString(Direction direction) { return nameOfEnum(kDirections, direction); }
std::optional<Direction> directionFromString(std::string_view text) { return enumFromName(kDirections, text); }

} // namespace stereoavoid
