#pragma once

#include "core/decision/WindowStats.h"

#include <string>
#include <vector>

namespace stereoavoid {

// Whether the matcher's maps make sense over a run. When most of the searched view has no
// disparity for several frames in a row, the likely causes are named (swapped cameras, a
// covered lens, a wrong calibration), so that an empty map is never read as free space.
class MapHealth
{
public:
    static constexpr double kMinMatchedShare = 0.2; // of the pixels in searched columns
    static constexpr int kFramesInARow = 3;

    // One frame's statistics; returns the warnings in force after it.
    std::vector<std::string> update(const FrameStats &stats);
    void reset() { m_poorFrames = 0; }

    // The share of the band's searched pixels (not in blind columns) that were matched.
    static double matchedShare(const FrameStats &stats);

private:
    int m_poorFrames = 0;
};

} // namespace stereoavoid
