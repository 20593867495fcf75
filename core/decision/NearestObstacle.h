#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/decision/WindowStats.h"

#include <optional>

namespace stereoavoid {

// The disparity of the nearest obstacle in one window over the statistics band: the value that
// `share` of the window's valid pixels reach or exceed. A high percentile rather than the
// maximum, so that a few false matches are not taken for an obstacle. Empty when the window
// has fewer than `minPixels` valid pixels. Floor pixels (SPEC 4b) are not obstacles: left out.
std::optional<double> nearestObstacleDisparity(const DisparityMap &map, const FrameStats &stats, int window,
                                               const FloorProfile &floor = {}, double share = 0.01,
                                               long long minPixels = 100);

} // namespace stereoavoid
