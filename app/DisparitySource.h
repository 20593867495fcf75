#pragma once

#include "app/CommandLine.h"
#include "core/DisparityMap.h"

#include <expected>
#include <string>

namespace stereoavoid {

struct LoadedDisparity {
    DisparityMap map;
    std::string source;
};

// The map that --disparity names, or the bundled sample when no source is given.
std::expected<LoadedDisparity, std::string> loadDisparity(const RunOptions &options);

} // namespace stereoavoid
