#pragma once

namespace stereoavoid {

// How stored values become pixels: d = stored / scale; `invalidValue` and any NaN or infinity
// mean "no disparity".
struct DisparityEncoding {
    double scale = 1.0;
    double invalidValue = 0.0;
};

} // namespace stereoavoid
