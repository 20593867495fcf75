#include "core/decision/Direction.h"

#include "core/base/EnumNames.h"

namespace stereoavoid {

namespace {

constexpr EnumNameTable<Direction, 4> kDirections{{
    {Direction::Forward, "forward"},
    {Direction::Left, "left"},
    {Direction::Right, "right"},
    {Direction::Rotate, "rotate"},
}};

} // namespace

std::string_view toString(Direction direction) { return nameOfEnum(kDirections, direction); }
std::optional<Direction> directionFromString(std::string_view text) { return enumFromName(kDirections, text); }

} // namespace stereoavoid
