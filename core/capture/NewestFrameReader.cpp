#include "core/capture/NewestFrameReader.h"

#include <chrono>
#include <thread>

namespace stereoavoid {

NewestFrameReader::NewestFrameReader(Read read, Release release) : m_shared(std::make_shared<Shared>())
{
    // Detached on purpose: joining would make stop() wait for a read that may take seconds. The
    // thread owns copies of everything it touches (the shared state, the read and the release).
    std::thread(&NewestFrameReader::run, m_shared, std::move(read), std::move(release)).detach();
}

NewestFrameReader::~NewestFrameReader()
{
    stop();
}

void NewestFrameReader::run(std::shared_ptr<Shared> shared, Read read, Release release)
{
    for (;;) {
        {
            const std::lock_guard lock(shared->mutex);
            if (shared->stopping)
                break;
        }
        auto frame = read();
        const std::int64_t readAtUs = std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count();
        const std::lock_guard lock(shared->mutex);
        if (!frame) {
            shared->error = frame.error();
            shared->changed.notify_all();
            break;
        }
        ++shared->read;
        if (shared->newest)
            ++shared->skipped;
        shared->newest = std::move(*frame);
        shared->newestReadAtUs = readAtUs;
        shared->changed.notify_all();
    }
    release();
}

NewestFrameReader::Result NewestFrameReader::waitForNewest(std::chrono::milliseconds timeout)
{
    std::unique_lock lock(m_shared->mutex);
    m_shared->changed.wait_for(lock, timeout, [&] {
        return m_shared->stopping || m_shared->newest.has_value() || m_shared->error.has_value();
    });
    Result result;
    if (m_shared->stopping) {
        result.kind = Result::Kind::Stopped;
    } else if (m_shared->newest) {
        result.kind = Result::Kind::Frame;
        result.frame = std::move(*m_shared->newest);
        result.readAtUs = m_shared->newestReadAtUs;
        m_shared->newest.reset();
    } else if (m_shared->error) {
        result.kind = Result::Kind::Failed;
        result.error = *m_shared->error;
    }
    return result;
}

void NewestFrameReader::stop()
{
    const std::lock_guard lock(m_shared->mutex);
    m_shared->stopping = true;
    m_shared->changed.notify_all();
}

long long NewestFrameReader::framesSkipped() const
{
    const std::lock_guard lock(m_shared->mutex);
    return m_shared->skipped;
}

long long NewestFrameReader::framesRead() const
{
    const std::lock_guard lock(m_shared->mutex);
    return m_shared->read;
}

} // namespace stereoavoid
