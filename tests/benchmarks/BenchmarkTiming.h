#pragma once

// Wall-clock timing for the benchmarks: milliseconds since a start, and the median of samples.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace stereoavoid {

using Clock = std::chrono::steady_clock;

inline double ms(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

inline double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

} // namespace stereoavoid
