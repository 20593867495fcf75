#pragma once

// Wall-clock timing for the benchmarks: milliseconds since a start (core/base), and the median of samples.
#include "core/base/Stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace stereoavoid {

using Clock = std::chrono::steady_clock;

inline double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

} // namespace stereoavoid
