#include "core/capture/ImageSequenceSource.h"

#include <memory>

namespace stereoavoid {

ImageSequenceSource::ImageSequenceSource(std::vector<StereoPairFiles> pairs, std::string description, Options options)
    : PairListSource("the sequence")
    , m_description(std::move(description))
    , m_calibrationFile(std::move(options.calibrationFile))
{
    std::vector<Pair> list;
    list.reserve(pairs.size());
    for (const StereoPairFiles &files : pairs)
        list.push_back({files.left, files.right, files.left});
    setPairs(std::move(list), options.loop, options.framesPerSecond);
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
    if (pairs().empty())
        return std::unexpected(m_description + ": no stereo pairs");
    return PairListSource::openDevice();
}

} // namespace stereoavoid
