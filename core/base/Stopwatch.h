#pragma once

#include <chrono>

namespace stereoavoid {

// Milliseconds on the monotonic clock since `start`, for stage timings.
inline double millisecondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace stereoavoid
