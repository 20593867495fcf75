#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/calibration/StereoCalibrator.h"

#include <opencv2/core.hpp>

#include <array>
#include <span>
#include <vector>

namespace stereoavoid {

// One board as a camera saw it: its corners and the outline through the four outer ones.
struct BoardView {
    bool left = true; // the left camera's view; else the right one's
    std::vector<cv::Point2f> corners;
    std::array<cv::Point2f, 4> outline; // first corner, end of the first row, last corner, start of the last row
};

// Where the used pairs' boards lie in the image. Gaps show where views are missing: the edges and
// corners of the image matter most for the distortion.
struct BoardCoverage {
    ImageSize imageSize; // the first used pair's; 0x0 when no pair is used
    std::vector<BoardView> boards; // left and right of every used pair of that size
    // The share of each camera's image inside at least one board outline, 0 to 1.
    double leftShare = 0.0;
    double rightShare = 0.0;
};

// The coverage by the pairs that are used, boards of innerCorners only (a pair detected with
// another board size is left out).
BoardCoverage boardCoverage(std::span<const PairOutcome> pairs, cv::Size innerCorners);

} // namespace stereoavoid
