#pragma once

#include "core/DisparityMap.h"
#include "core/DisparityReader.h"

#include <expected>
#include <string>

namespace stereoavoid {

// Samples compiled into the program, so that it runs on a fresh machine with no data at all.
struct BundledSample {
    // The Middlebury Teddy ground-truth disparity map (stored value / 4 = pixels).
    static constexpr const char *kDisparityName = "sample:middlebury-teddy/disp2.png";
    static DisparityEncoding disparityEncoding() { return DisparityEncoding{4.0, 0.0}; }
    static std::expected<DisparityMap, std::string> disparityMap();

    // The five raw Bumblebee2 scene pairs and their calibration (stereo.yaml), unpacked into a
    // folder that lives as long as the program. The scenes are NAME_left.jpg / NAME_right.jpg.
    static std::expected<std::string, std::string> bumblebeeFolder();
};

} // namespace stereoavoid
