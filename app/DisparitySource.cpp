#include "app/DisparitySource.h"

#include "core/BundledSample.h"
#include "core/DisparityReader.h"

namespace stereoavoid {

std::expected<LoadedDisparity, std::string> loadDisparity(const RunOptions &options)
{
    if (options.disparityFile) {
        const std::string path = options.disparityFile->toStdString();
        auto map = readDisparityMap(path, options.settings.disparityEncoding);
        if (!map)
            return std::unexpected(map.error());
        return LoadedDisparity{std::move(*map), path};
    }
    auto map = BundledSample::disparityMap();
    if (!map)
        return std::unexpected(map.error());
    return LoadedDisparity{std::move(*map), BundledSample::kDisparityName};
}

} // namespace stereoavoid
