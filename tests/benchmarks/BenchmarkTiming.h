#pragma once

// Wall-clock timing for the benchmarks: milliseconds since a start (core/base), and the median of samples.
#include "core/base/Stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace stereoavoid {

using Clock = std::chrono::steady_clock;

inline double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// A median with its spread: the 25th and 75th percentiles of the samples (at least 5).
struct Spread {
    double median = 0.0, low = 0.0, high = 0.0;
    std::size_t samples = 0;
};

inline Spread spreadOf(std::vector<double> v)
{
    Spread s;
    s.samples = v.size();
    if (v.empty())
        return s;
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * double(v.size() - 1) + 0.5)]; };
    s.median = median(v);
    s.low = at(0.25);
    s.high = at(0.75);
    return s;
}

// "12.34 [12.10-12.80]": median [25th-75th percentile], with the given decimals.
inline std::string formatSpread(const Spread &s, int decimals = 2)
{
    char text[96];
    std::snprintf(text, sizeof text, "%.*f [%.*f-%.*f]", decimals, s.median, decimals, s.low, decimals, s.high);
    return text;
}

// Per-run ratios a[i] / b[i] of samples measured in pairs in one run.
inline std::vector<double> ratiosOf(const std::vector<double> &a, const std::vector<double> &b)
{
    std::vector<double> r;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        r.push_back(b[i] > 0.0 ? a[i] / b[i] : 0.0);
    return r;
}

// The CPU's model line (lscpu's "Model name"), printed beside every timing.
inline std::string cpuModel()
{
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpuinfo, line)) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    }
    return "unknown";
}

} // namespace stereoavoid
