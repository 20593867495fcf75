#pragma once

#include <opencv2/core.hpp>

#include <expected>
#include <string>

namespace stereoavoid {

struct ImagePair {
    cv::Mat left;  // 8-bit, grey or BGR as stored
    cv::Mat right;
};

// Reads one image; errors name the file and what is wrong.
std::expected<cv::Mat, std::string> readImage(const std::string &path);
// Reads a left and a right image and checks that they form a pair (one size, one type).
std::expected<ImagePair, std::string> readImagePair(const std::string &leftPath, const std::string &rightPath);

} // namespace stereoavoid
