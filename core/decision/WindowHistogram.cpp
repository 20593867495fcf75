#include "core/decision/WindowHistogram.h"

#include <algorithm>
#include <limits>

namespace stereoavoid {

std::array<WindowHistogram, kWindowCount> computeWindowHistograms(const DisparityMap &map,
                                                                  const FrameStats &stats,
                                                                  double maxDisparity,
                                                                  int bins)
{
    bins = std::max(bins, 1);
    const double binWidth = maxDisparity > 0.0 ? maxDisparity / bins : 0.0;
    // With no usable range every valid pixel lands in bin 0. A division (not a product with
    // 1 / binWidth, which is inexact) keeps values on a bin edge in the bin that starts there.
    const double divisor = binWidth > 0.0 ? binWidth : std::numeric_limits<double>::infinity();
    const double lastBin = bins - 1;

    std::array<WindowHistogram, kWindowCount> histograms;
    for (WindowHistogram &h : histograms) {
        h.binWidth = binWidth;
        h.counts.assign(static_cast<std::size_t>(bins), 0);
    }

    // Stats computed for another map must not read outside this one.
    const int top = std::clamp(stats.rows.top, 0, map.height());
    const int bottom = std::clamp(stats.rows.bottom, top, map.height());
    std::array<int, kWindowCount> begin{};
    std::array<int, kWindowCount> end{};
    for (int k = 0; k < kWindowCount; ++k) {
        begin[k] = std::clamp(stats.windows[k].x, 0, map.width());
        end[k] = std::clamp(stats.windows[k].x + stats.windows[k].width, begin[k], map.width());
    }

    for (int y = top; y < bottom; ++y) {
        const float *row = map.pixels.ptr<float>(y);
        for (int k = 0; k < kWindowCount; ++k) {
            long long *counts = histograms[k].counts.data();
            long long invalid = 0;
            for (int x = begin[k]; x < end[k]; ++x) {
                const float v = row[x];
                // The same validity test as computeWindowStats: only NaN is unknown.
                if (v != v) {
                    ++invalid;
                    continue;
                }
                // Written so that NaN positions (inf / inf) and infinities stay in range: a cast
                // of an out-of-range double to int is undefined.
                const double position = static_cast<double>(v) / divisor;
                const double clamped = position >= lastBin ? lastBin : (position > 0.0 ? position : 0.0);
                ++counts[static_cast<int>(clamped)];
            }
            histograms[k].invalid += invalid;
        }
    }
    return histograms;
}

} // namespace stereoavoid
