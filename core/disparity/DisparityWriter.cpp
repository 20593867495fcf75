#include "core/disparity/DisparityWriter.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

std::expected<void, std::string> writeDisparityPng(const DisparityMap &map, const std::string &path)
{
    cv::Mat1w stored(map.pixels.size());
    for (int y = 0; y < map.pixels.rows; ++y) {
        const float *in = map.pixels.ptr<float>(y);
        ushort *out = stored.ptr<ushort>(y);
        for (int x = 0; x < map.pixels.cols; ++x) {
            const double d = in[x];
            out[x] = std::isnan(d) ? ushort(0) : static_cast<ushort>(std::clamp(std::round(d * 256.0), 0.0, 65535.0));
        }
    }
    try {
        if (!cv::imwrite(path, stored))
            return std::unexpected(path + ": cannot be written");
    } catch (const cv::Exception &e) {
        return std::unexpected(path + ": cannot be written (" + e.msg + ")");
    }
    return {};
}

} // namespace stereoavoid
