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

QImage aboveThresholdMask(const DisparityMap &map, double threshold, const FloorProfile &floor)
{
    cv::Mat1b above;
    cv::compare(map.pixels, threshold, above, cv::CMP_GT);
    if (!floor.empty())
        above.setTo(0, floorMask(map, floor));
    return alphaImage(above);
}

QImage floorMaskImage(const DisparityMap &map, const FloorProfile &floor)
{
    return floor.empty() ? QImage() : alphaImage(floorMask(map, floor));
}

} // namespace stereoavoid
