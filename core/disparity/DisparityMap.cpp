#include "core/disparity/DisparityMap.h"

namespace stereoavoid {

cv::Mat1b DisparityMap::validMask() const
{
    cv::Mat1b mask;
    cv::compare(pixels, pixels, mask, cv::CMP_EQ); // NaN is the only value unequal to itself
    return mask;
}

} // namespace stereoavoid
