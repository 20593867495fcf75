#pragma once

#include "core/disparity/DisparityMap.h"

namespace stereoavoid {

// Quality of a disparity map against ground truth, over the pixels whose truth is known and that
// lie at least `border` pixels inside the image. A pixel with no estimate counts as bad.
struct DisparityScore {
    long long scored = 0;   // pixels with known truth inside the border
    long long bad = 0;      // |d - truth| > tolerance, or no estimate
    long long missing = 0;  // no estimate
    double rmsError = 0.0;  // over the pixels that have an estimate

    double badRate() const { return scored > 0 ? double(bad) / double(scored) : 0.0; }
    double missingRate() const { return scored > 0 ? double(missing) / double(scored) : 0.0; }
};

DisparityScore scoreDisparity(const DisparityMap &estimate, const DisparityMap &truth, double tolerance = 1.0,
                              int border = 10, int firstColumn = 0);

} // namespace stereoavoid
