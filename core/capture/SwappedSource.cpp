#include "core/capture/SwappedSource.h"

#include <utility>

namespace stereoavoid {

SwappedSource::SwappedSource(std::unique_ptr<FrameSource> inner) : m_inner(std::move(inner))
{
    // The inner source's searching, streaming and failures are this one's; its close is
    // reported by this one's.
    m_inner->setStatusListener([this](const SourceStatus &status) {
        if (status.state != SourceState::Closed)
            reportStatus(status.state, status.message);
    });
}

std::string SwappedSource::description() const
{
    return m_inner->description() + " (left and right swapped)";
}

std::expected<void, std::string> SwappedSource::openDevice()
{
    return m_inner->open();
}

std::expected<CapturedPair, GrabError> SwappedSource::grabFrame(std::chrono::milliseconds timeout)
{
    auto pair = m_inner->grab(timeout);
    if (pair)
        std::swap(pair->left, pair->right);
    return pair;
}

void SwappedSource::closeDevice()
{
    m_inner->close();
}

} // namespace stereoavoid
