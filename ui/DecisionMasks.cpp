#include "ui/DecisionMasks.h"

#include <opencv2/core.hpp>

#include <cstring>

namespace stereoavoid {

namespace {

QImage alphaImage(const cv::Mat1b &mask)
{
    QImage image(mask.cols, mask.rows, QImage::Format_Alpha8);
    for (int y = 0; y < mask.rows; ++y)
        std::memcpy(image.scanLine(y), mask.ptr(y), static_cast<std::size_t>(mask.cols));
    return image;
}

} // namespace

DecisionMasks decisionMasks(const DisparityMap &map, double threshold, const FloorProfile &floor)
{
    cv::Mat1b above;
    cv::compare(map.pixels, threshold, above, cv::CMP_GT);
    DecisionMasks masks;
    if (!floor.empty()) {
        const cv::Mat1b floorPixels = floorMask(map, floor);
        above.setTo(0, floorPixels);
        masks.floor = alphaImage(floorPixels);
    }
    masks.above = alphaImage(above);
    return masks;
}

} // namespace stereoavoid
