#pragma once

#include <opencv2/core.hpp>

namespace stereoavoid {

// A dense disparity map in pixels at the processed resolution, left image as reference.
// Pixels without a disparity hold NaN, so the map is its own validity mask.
struct DisparityMap {
    cv::Mat1f pixels;
    // The leftmost columns in which the matcher searched no disparity at all (SPEC section 2).
    int blindColumns = 0;

    int width() const { return pixels.cols; }
    int height() const { return pixels.rows; }
    bool empty() const { return pixels.empty(); }
    // 255 where a disparity is known, 0 elsewhere.
    cv::Mat1b validMask() const;
};

} // namespace stereoavoid
