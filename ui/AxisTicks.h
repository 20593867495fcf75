#pragma once

#include <cmath>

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

} // namespace stereoavoid
