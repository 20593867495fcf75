#pragma once

#include "core/DisparityMap.h"
#include "core/DisparityReader.h"

#include <expected>
#include <string>

namespace stereoavoid {

// The sample compiled into the program, so that it runs on a fresh machine with no data at all:
// the Middlebury Teddy ground-truth disparity map (stored value / 4 = pixels).
struct BundledSample {
    static constexpr const char *kName = "sample:middlebury-teddy/disp2.png";
    static DisparityEncoding encoding() { return DisparityEncoding{4.0, 0.0}; }
    static std::expected<DisparityMap, std::string> disparityMap();
};

} // namespace stereoavoid
