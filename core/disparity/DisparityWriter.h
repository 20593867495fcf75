#pragma once

#include "core/disparity/DisparityMap.h"

#include <expected>
#include <string>

namespace stereoavoid {

// Saves a map as a 16-bit PNG with value = round(d x 256) and 0 = invalid (SPEC section 5);
// read it back with --disparity-scale 256. Disparities below 1/512 px, negative ones
// included, cannot be told from "invalid" in this format and are written as 0.
std::expected<void, std::string> writeDisparityPng(const DisparityMap &map, const std::string &path);

} // namespace stereoavoid
