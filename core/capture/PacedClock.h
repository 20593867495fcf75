#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace stereoavoid {

// Paces a source to a frame period; the wait ends at once when cancelled from another thread.
class PacedClock
{
public:
    void setPeriod(std::chrono::microseconds period) { m_period = period; }
    std::chrono::microseconds period() const { return m_period; }
    void restart();
    // Waits for the next frame's time, one period after the last. False when cancelled.
    bool waitForNextFrame() { return waitAfter(m_period); }
    // Waits until `gap` after the last frame's time (the first frame goes at once).
    bool waitAfter(std::chrono::microseconds gap);
    // When the frame last waited for was due: a paced source's capture time, as a camera's would
    // be, also when the wait returned late (the thread was not scheduled at once).
    std::chrono::steady_clock::time_point frameTime() const;
    void cancel();

private:
    std::chrono::microseconds m_period{0};
    std::chrono::steady_clock::time_point m_next{};
    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_cancelled = false;
};

} // namespace stereoavoid
