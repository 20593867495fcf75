#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

namespace stereoavoid {

// A mailbox of one: a new item replaces one not yet taken, which counts as dropped. The
// producer never waits and the consumer always gets the newest item.
template <typename T>
class LatestSlot
{
public:
    // True when an unread item was replaced.
    bool put(T item)
    {
        bool replaced = false;
        {
            const std::lock_guard lock(m_mutex);
            replaced = m_item.has_value();
            if (replaced)
                ++m_dropped;
            m_item = std::move(item);
        }
        m_ready.notify_one();
        return replaced;
    }

    // Puts only into an empty slot, never over an item waiting to be taken. True when put.
    bool putIfEmpty(T item)
    {
        {
            const std::lock_guard lock(m_mutex);
            if (m_item.has_value())
                return false;
            m_item = std::move(item);
        }
        m_ready.notify_one();
        return true;
    }

    // Waits up to `timeout` for an item; none when the wait ran out or the slot was woken.
    std::optional<T> take(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_mutex);
        m_ready.wait_for(lock, timeout, [this] { return m_item.has_value() || m_woken; });
        m_woken = false;
        std::optional<T> item = std::move(m_item);
        m_item.reset();
        lock.unlock();
        m_emptied.notify_all();
        return item;
    }

    std::optional<T> tryTake()
    {
        std::optional<T> item;
        {
            const std::lock_guard lock(m_mutex);
            item = std::move(m_item);
            m_item.reset();
        }
        m_emptied.notify_all();
        return item;
    }

    // For a producer that must not drop: waits up to `timeout` until the item was taken.
    bool waitUntilEmpty(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_mutex);
        return m_emptied.wait_for(lock, timeout, [this] { return !m_item.has_value(); });
    }

    // Ends a take() that is waiting, with or without an item.
    void wake()
    {
        {
            const std::lock_guard lock(m_mutex);
            m_woken = true;
        }
        m_ready.notify_all();
        m_emptied.notify_all();
    }

    void clear()
    {
        {
            const std::lock_guard lock(m_mutex);
            m_item.reset();
        }
        m_emptied.notify_all();
    }

    bool hasItem() const
    {
        const std::lock_guard lock(m_mutex);
        return m_item.has_value();
    }

    long long dropped() const
    {
        const std::lock_guard lock(m_mutex);
        return m_dropped;
    }

private:
    mutable std::mutex m_mutex;
    std::condition_variable m_ready;
    std::condition_variable m_emptied;
    std::optional<T> m_item;
    long long m_dropped = 0;
    bool m_woken = false;
};

} // namespace stereoavoid
