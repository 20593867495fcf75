#pragma once

#include <opencv2/core.hpp>

#include <expected>
#include <string>

namespace stereoavoid {

// What every matcher asks of a pair before it matches: two 8-bit images of one size and the
// same channels, at least one block wide and high. The message says what is wrong.
std::expected<void, std::string> checkStereoPair(const cv::Mat &left, const cv::Mat &right, int blockSize);

} // namespace stereoavoid
