#pragma once

#include <optional>
#include <string_view>

namespace stereoavoid {

// What a decision method suggests to the robot. Stop: nothing is known in any window (SPEC 4a),
// or, on the stream, results are stale or the operator stopped the robot.
enum class Direction { Forward, Left, Right, Rotate, Stop };
constexpr int kDirectionCount = 5;

std::string_view toString(Direction direction);
std::optional<Direction> directionFromString(std::string_view text);

} // namespace stereoavoid
