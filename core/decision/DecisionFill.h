#pragma once

#include "core/disparity/DisparityMap.h"

#include <cstdint>
#include <optional>
#include <string_view>

namespace stereoavoid {

// Which of a hole's two neighbours it takes (SPEC 4d). Near, the larger disparity, errs toward
// an obstacle: a hole on a near object then counts as near, never as free space.
enum class FillMode { Off, Near, Far };

std::string_view toString(FillMode mode);
std::optional<FillMode> fillModeFromString(std::string_view text);

struct FillParameters {
    FillMode mode = FillMode::Near;
    // Longer runs stay invalid, in pixels at the processed resolution.
    int maxRun = 64;

    bool operator==(const FillParameters &) const = default;
};

// The map the decisions read (SPEC 4d, step 3): on each row, every run of invalid pixels with a
// valid pixel on both sides, at most maxRun long, takes the larger (Near) or smaller (Far) of the
// two. The blind band and runs that touch the image's edge are never filled. `filled` keeps
// `raw`'s blind band; returns the number of pixels filled (0 and a plain copy for Off).
std::int64_t fillForDecision(const DisparityMap &raw, const FillParameters &parameters, DisparityMap &filled);

} // namespace stereoavoid
