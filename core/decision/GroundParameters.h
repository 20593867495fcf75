#pragma once

#include <optional>
#include <string_view>

namespace stereoavoid {

// How floor pixels are told apart from obstacles (SPEC 4b).
enum class GroundMode {
    Off,   // every pixel counts, floor included (the paper's behaviour)
    Model, // the floor of the given camera mount
    Fit    // the floor fitted to each frame's map, starting from the given mount
};

// Where the camera sits above a flat floor: its height and its pitch, down positive.
struct CameraMount {
    double heightM = 0.0;
    double pitchDeg = 0.0;
    bool operator==(const CameraMount &) const = default;
};

struct GroundParameters {
    GroundMode mode = GroundMode::Off;
    // The mount as the operator gave it; empty when not given (a simulated source then gives its
    // own camera's). Both are needed: a pitch that is wrong by default could label an obstacle
    // as floor, so there is no default.
    std::optional<double> heightM;
    std::optional<double> pitchDeg;
    // A valid pixel within this many pixels of the floor's disparity on its row is floor.
    double tolerancePx = 3.0;

    // The given mount when both parts are given.
    std::optional<CameraMount> mount() const;
    bool operator==(const GroundParameters &) const = default;
};

// The mount to use: each part as given, else the source's (a simulated camera's); empty when a part
// is known from neither.
std::optional<CameraMount> resolveMount(const GroundParameters &parameters, const std::optional<CameraMount> &ofSource);

std::string_view toString(GroundMode mode);
std::optional<GroundMode> groundModeFromString(std::string_view text);

} // namespace stereoavoid
