#pragma once

#include <opencv2/core/types.hpp>

#include <string>

namespace stereoavoid {

// The largest image side (and pixel count along one) a file may give: beyond any camera's, and
// small enough that sums and products of a few of them stay inside an int and a size_t.
inline constexpr int kLargestImageSide = 65535;

// "640x480": how sizes read in messages.
inline std::string sizeText(int width, int height)
{
    return std::to_string(width) + "x" + std::to_string(height);
}

inline std::string sizeText(cv::Size size)
{
    return sizeText(size.width, size.height);
}

} // namespace stereoavoid
