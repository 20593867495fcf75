#include "core/capture/PairListSource.h"

#include "core/io/ImagePairReader.h"

namespace stereoavoid {

void PairListSource::setPairs(std::vector<Pair> pairs, bool loop, double framesPerSecond)
{
    m_pairs = std::move(pairs);
    m_loop = loop;
    m_clock.setPeriod(framesPerSecond > 0.0 ? std::chrono::microseconds(static_cast<long long>(1e6 / framesPerSecond))
                                            : std::chrono::microseconds(0));
}

std::expected<void, std::string> PairListSource::openDevice()
{
    m_next = 0;
    m_clock.restart();
    reportStatus(SourceState::Streaming);
    return {};
}

std::expected<CapturedPair, GrabError> PairListSource::grabFrame(std::chrono::milliseconds)
{
    if (m_next >= m_pairs.size()) {
        if (!m_loop)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": end of " + m_ending});
        m_next = 0;
    }
    if (!m_clock.waitAfter(gapBefore(m_next)))
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": closed"});

    const Pair &files = m_pairs[m_next++];
    auto pair = readImagePair(files.left, files.right);
    if (!pair)
        return std::unexpected(GrabError{GrabError::Kind::Failed, pair.error()});
    CapturedPair frame;
    frame.left = std::move(pair->left);
    frame.right = std::move(pair->right);
    frame.origin = files.origin;
    return frame;
}

void PairListSource::closeDevice() { m_clock.cancel(); }

std::chrono::microseconds PairListSource::gapBefore(std::size_t) const { return m_clock.period(); }

} // namespace stereoavoid
