#include "core/capture/ImageSequenceSource.h"

#include "core/io/ImagePairReader.h"

#include <memory>

namespace stereoavoid {

ImageSequenceSource::ImageSequenceSource(std::vector<StereoPairFiles> pairs, std::string description, Options options)
    : m_pairs(std::move(pairs))
    , m_description(std::move(description))
    , m_options(std::move(options))
{
    if (m_options.framesPerSecond > 0.0)
        m_clock.setPeriod(std::chrono::microseconds(static_cast<long long>(1e6 / m_options.framesPerSecond)));
}

std::expected<std::unique_ptr<ImageSequenceSource>, std::string> ImageSequenceSource::fromFolder(const std::string &folder,
                                                                                                 Options options)
{
    auto pairs = listStereoPairs(folder);
    if (!pairs)
        return std::unexpected(pairs.error());
    return std::make_unique<ImageSequenceSource>(std::move(*pairs), "dir:" + folder, std::move(options));
}

std::expected<void, std::string> ImageSequenceSource::openDevice()
{
    if (m_pairs.empty())
        return std::unexpected(m_description + ": no stereo pairs");
    m_next = 0;
    m_clock.restart();
    reportStatus(SourceState::Streaming);
    return {};
}

std::expected<CapturedPair, GrabError> ImageSequenceSource::grabFrame(std::chrono::milliseconds)
{
    if (m_next >= m_pairs.size()) {
        if (!m_options.loop)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": end of the sequence"});
        m_next = 0;
    }
    if (!m_clock.waitForNextFrame())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, m_description + ": closed"});

    const StereoPairFiles &files = m_pairs[m_next++];
    auto pair = readImagePair(files.left, files.right);
    if (!pair)
        return std::unexpected(GrabError{GrabError::Kind::Failed, pair.error()});
    CapturedPair frame;
    frame.left = std::move(pair->left);
    frame.right = std::move(pair->right);
    frame.origin = files.left;
    return frame;
}

void ImageSequenceSource::closeDevice() { m_clock.cancel(); }

} // namespace stereoavoid
