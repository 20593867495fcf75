#pragma once

#include "core/decision/Decision.h"
#include "core/settings/Settings.h"

#include <array>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

namespace stereoavoid {

// One swept parameter: --sweep threshold=80:160:10, rate=0.1:0.3:0.05, method=mean,multi.
struct SweepAxis {
    std::string key;
    std::vector<std::string> values; // as the parameter table parses them
};

// Only decision parameters can be swept: the disparity of each frame is computed once and
// decided again for every setting.
std::expected<SweepAxis, std::string> parseSweepAxis(std::string_view text);

struct SweepSetting {
    std::string label; // "threshold=90 rate=0.2"
    Settings settings;
};

// Every combination of the axes' values (the first axis varies slowest), on top of `base`.
std::expected<std::vector<SweepSetting>, std::string> expandSweep(const Settings &base, const std::vector<SweepAxis> &axes);

// How often each direction was suggested under one setting.
struct SweepCount {
    std::string label;
    std::array<long long, kDirectionCount> counts{}; // forward, left, right, rotate, stop
    long long total() const { return counts[0] + counts[1] + counts[2] + counts[3] + counts[4]; }
    void add(Direction d) { ++counts[static_cast<std::size_t>(d)]; }
};

} // namespace stereoavoid
