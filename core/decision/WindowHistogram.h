#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/decision/WindowStats.h"

#include <array>
#include <vector>

namespace stereoavoid {

// The disparities of one window over the statistics band, binned over [0, maxDisparity].
// Bin i holds [i * binWidth, (i + 1) * binWidth); values beyond the range clamp into the first
// or last bin, so that the counts add up to the window's valid pixels (WindowStats::valid).
struct WindowHistogram {
    double binWidth = 0.0;
    std::vector<long long> counts;
    long long invalid = 0; // pixels without a disparity, kept apart from the bins
};

// One pass over the band described by `stats` (rows and window columns, as computed by
// computeWindowStats for the same map); no allocation beyond the result. `bins` below 1 is
// taken as 1.
std::array<WindowHistogram, kWindowCount> computeWindowHistograms(const DisparityMap &map,
                                                                  const FrameStats &stats,
                                                                  double maxDisparity,
                                                                  int bins = 64);

} // namespace stereoavoid
