#include "core/decision/NearestObstacle.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stereoavoid {

std::optional<double> nearestObstacleDisparity(const DisparityMap &map, const FrameStats &stats, int window,
                                               const FloorProfile &floor, double share, long long minPixels)
{
    if (window < 0 || window >= kWindowCount)
        return std::nullopt;
    const WindowStats &w = stats.windows[static_cast<std::size_t>(window)];
    // Stats computed for another map must not read outside this one.
    const int top = std::clamp(stats.rows.top, 0, map.height());
    const int bottom = std::clamp(stats.rows.bottom, top, map.height());
    const int begin = std::clamp(w.x, 0, map.width());
    const int end = std::clamp(w.x + w.width, begin, map.width());

    std::vector<float> valid;
    valid.reserve(static_cast<std::size_t>(bottom - top) * static_cast<std::size_t>(end - begin));
    for (int y = top; y < bottom; ++y) {
        const float *row = map.pixels.ptr<float>(y);
        for (int x = begin; x < end; ++x) {
            if (row[x] == row[x] && !floor.isFloor(y, row[x])) // the statistics' validity: only NaN is unknown
                valid.push_back(row[x]);
        }
    }
    if (valid.empty() || static_cast<long long>(valid.size()) < std::max(1LL, minPixels))
        return std::nullopt;
    // The k-th largest, k = ceil(share * V), so that `share` of the valid pixels are at or above it.
    const double k = std::ceil(std::clamp(share, 0.0, 1.0) * double(valid.size()));
    const std::size_t rank = static_cast<std::size_t>(std::max(1.0, k)) - 1;
    std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(rank), valid.end(), std::greater<>());
    return valid[rank];
}

} // namespace stereoavoid
