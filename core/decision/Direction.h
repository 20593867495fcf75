#pragma once

#include <optional>
#include <string_view>

namespace stereoavoid {

// What a decision method suggests to the robot.
enum class Direction { Forward, Left, Right, Rotate };

std::string_view toString(Direction direction);
std::optional<Direction> directionFromString(std::string_view text);

} // namespace stereoavoid
