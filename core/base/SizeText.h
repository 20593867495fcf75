#pragma once

#include <opencv2/core/types.hpp>

#include <string>

namespace stereoavoid {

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
