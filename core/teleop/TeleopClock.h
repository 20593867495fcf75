#pragma once

#include <cstdint>
#include <functional>

namespace stereoavoid {

// The teleoperation link's two times, injectable so that the watchdog and the repeated stop are
// tested without sleeping: a monotonic one for every rule about time (a wall clock that an NTP
// step sets back would delay a stop), and the wall clock written into each datagram.
struct TeleopClock {
    std::function<std::int64_t()> monotonicMs;
    std::function<std::int64_t()> unixMs;

    static TeleopClock system();
};

} // namespace stereoavoid
