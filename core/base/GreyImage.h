#pragma once

#include <opencv2/core/mat.hpp>

namespace stereoavoid {

// `image` as one channel: itself when it is grey already, else converted from BGR or BGRA into
// `scratch`, which the caller keeps so that a stream of frames reuses its buffer.
const cv::Mat &asGrey(const cv::Mat &image, cv::Mat &scratch);

} // namespace stereoavoid
