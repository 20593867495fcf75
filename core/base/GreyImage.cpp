#include "core/base/GreyImage.h"

#include <opencv2/imgproc.hpp>

namespace stereoavoid {

const cv::Mat &asGrey(const cv::Mat &image, cv::Mat &scratch)
{
    if (image.channels() == 1)
        return image;
    cv::cvtColor(image, scratch, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return scratch;
}

} // namespace stereoavoid
