#include "core/stereo/StereoPairCheck.h"

#include "core/base/SizeText.h"

#include <algorithm>

namespace stereoavoid {

std::expected<void, std::string> checkStereoPair(const cv::Mat &left, const cv::Mat &right, int blockSize)
{
    if (left.empty() || right.empty())
        return std::unexpected(std::string("stereo matching needs two images"));
    if (left.size() != right.size())
        return std::unexpected("left is " + sizeText(left.size()) + " and right is " + sizeText(right.size())
                               + "; a stereo pair has one size");
    if (left.depth() != CV_8U || right.depth() != CV_8U || left.channels() != right.channels())
        return std::unexpected(std::string("stereo matching needs 8-bit images with the same channels"));
    if (blockSize > std::min(left.cols, left.rows))
        return std::unexpected("--block-size: " + std::to_string(blockSize) + " is larger than the "
                               + sizeText(left.size()) + " images");
    return {};
}

} // namespace stereoavoid
