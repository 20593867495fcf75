#pragma once

namespace stereoavoid {

// How stored values become pixels: d = stored / scale; `invalidValue`, any NaN or infinity, and
// any d below `minDisparity` (the search range's smallest disparity: nothing nearer the far end
// can be a match) mean "no disparity".
struct DisparityEncoding {
    double scale = 1.0;
    double invalidValue = 0.0;
    double minDisparity = 0.0;
};

} // namespace stereoavoid
