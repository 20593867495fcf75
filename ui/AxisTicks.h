#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace stereoavoid {

// A tick step for an axis: 1, 2 or 5 times a power of ten, at least `raw`.
inline double niceStep(double raw)
{
    if (!(raw > 0.0) || !std::isfinite(raw))
        return 1.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0}) {
        if (m * magnitude >= raw)
            return m * magnitude;
    }
    return 10.0 * magnitude;
}

// Ticks for an axis that counts frames up to `most`: whole numbers from 0, about four steps, the
// last at or above `most` (the axis's top).
inline std::vector<long long> frameCountTicks(long long most)
{
    const long long step = std::max(1LL, static_cast<long long>(std::ceil(niceStep(double(std::max(1LL, most)) / 4.0))));
    std::vector<long long> ticks{0};
    while (ticks.back() < most)
        ticks.push_back(ticks.back() + step);
    if (ticks.size() == 1)
        ticks.push_back(step);
    return ticks;
}

} // namespace stereoavoid
