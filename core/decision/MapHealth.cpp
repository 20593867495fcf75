#include "core/decision/MapHealth.h"

#include <cmath>

namespace stereoavoid {

double MapHealth::matchedShare(const FrameStats &stats)
{
    std::int64_t searched = 0, valid = 0;
    for (const WindowStats &w : stats.windows) {
        searched += w.pixels - w.blind;
        valid += w.valid;
    }
    return searched > 0 ? static_cast<double>(valid) / static_cast<double>(searched) : 0.0;
}

std::vector<std::string> MapHealth::update(const FrameStats &stats)
{
    const double share = matchedShare(stats);
    m_poorFrames = share < kMinMatchedShare ? m_poorFrames + 1 : 0;
    if (m_poorFrames < kFramesInARow)
        return {};
    const int percent = static_cast<int>(std::lround(100.0 * share));
    return {"only " + std::to_string(percent) + " % of the searched view matched, " + std::to_string(m_poorFrames)
            + " frames in a row: are the left and right cameras swapped (--swap-left-right), a lens covered or "
              "dirty, the calibration not this camera's, or the view without texture?"};
}

} // namespace stereoavoid
