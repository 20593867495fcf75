#include "core/capture/PacedClock.h"

namespace stereoavoid {

void PacedClock::restart()
{
    const std::lock_guard lock(m_mutex);
    m_cancelled = false;
    m_next = {};
}

bool PacedClock::waitAfter(std::chrono::microseconds gap)
{
    std::unique_lock lock(m_mutex);
    if (m_cancelled)
        return false;
    const auto now = std::chrono::steady_clock::now();
    if (m_next == std::chrono::steady_clock::time_point{} || m_next + gap < now - gap)
        m_next = now; // the first frame, or far behind: do not rush to catch up
    else
        m_next += gap;
    if (gap.count() <= 0 || m_next <= now)
        return true;
    return !m_wake.wait_until(lock, m_next, [this] { return m_cancelled; });
}

std::chrono::steady_clock::time_point PacedClock::frameTime() const
{
    const std::lock_guard lock(m_mutex);
    return m_next;
}

void PacedClock::cancel()
{
    {
        const std::lock_guard lock(m_mutex);
        m_cancelled = true;
    }
    m_wake.notify_all();
}

} // namespace stereoavoid
