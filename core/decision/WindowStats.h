#pragma once

#include "core/decision/DecisionParameters.h"
#include "core/decision/FloorModel.h"
#include "core/disparity/DisparityMap.h"

#include <array>
#include <cstdint>
#include <string_view>

namespace stereoavoid {

enum WindowIndex : int { LeftWindow = 0, CenterWindow = 1, RightWindow = 2 };
constexpr int kWindowCount = 3;

std::string_view windowName(int index);

// Rows [top, bottom) of the statistics band.
struct RowRange {
    int top = 0;
    int bottom = 0;
    int count() const { return bottom - top; }
    bool operator==(const RowRange &) const = default;
};

// Fractions of the height, rounded down to whole rows (SPEC section 3).
RowRange rowsOfBand(const Band &band, int height);

// The raw counts of one window over the band (SPEC section 3), before any invalid policy.
struct WindowStats {
    int x = 0;     // first column
    int width = 0; // number of columns
    std::int64_t pixels = 0; // N
    std::int64_t valid = 0;  // V
    std::int64_t above = 0;  // A: valid pixels with D > T (floor pixels never are)
    std::int64_t floor = 0;  // F: valid pixels that are floor (SPEC 4b); they count as disparity 0
    std::int64_t blind = 0;  // pixels in columns where the matcher searched nothing
    double sum = 0.0;        // S: sum of valid disparities, floor pixels as 0
    // Of valid and floor, the pixels the fill of SPEC 4d gave a disparity: the known share leaves
    // them out, so a filled hole never makes a window look known.
    std::int64_t filled = 0;
    std::int64_t filledFloor = 0;
};

struct FrameStats {
    int width = 0;
    int height = 0;
    RowRange rows;
    double threshold = 0.0;
    int blindColumns = 0; // leftmost columns where nothing was searched
    std::array<WindowStats, kWindowCount> windows{};
};

// Columns [floor(k W / 3), floor((k + 1) W / 3)) of window k.
std::array<WindowStats, kWindowCount> windowColumns(int width);

// One pass over the band of the map; with a floor profile, floor pixels count as disparity 0.
// `matched` is the matcher's raw map when `map` is its fill (SPEC 4d); null when they are one.
FrameStats computeWindowStats(const DisparityMap &map, double threshold, const Band &band,
                              const FloorProfile &floor = {}, const DisparityMap *matched = nullptr);

// What the decision methods read of a window once the invalid policy is applied.
struct WindowSummary {
    double mean = 0.0;       // +infinity when nothing is known (policy exclude, V = 0)
    double fraction = 0.0;   // above / denominator of the policy
    std::int64_t above = 0;  // A of SPEC 3 under the policy (obstacle: with the N - V invalid pixels)
    double known = 1.0;      // q, the share of the window that the matcher matched (SPEC 4a)
    bool unknown = false;    // q below min-known: never an outcome
};

// q = (V - F) / (N - F) over what the matcher matched (SPEC 4a: floor pixels leave both terms, so a
// textured floor never makes a textureless wall above it look known); 1 for a window without
// pixels or all floor.
double knownShare(const WindowStats &stats);

// Section 3's mean, fraction and A, and section 4a's known share; minKnown 0 marks nothing unknown.
WindowSummary summarize(const WindowStats &stats, InvalidPolicy policy, double maxDisparity, double minKnown = 0.0);

} // namespace stereoavoid
