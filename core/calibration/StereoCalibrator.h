#pragma once

#include "core/calibration/StereoCalibration.h"

#include <opencv2/core.hpp>

#include <expected>
#include <limits>
#include <string>
#include <vector>

namespace stereoavoid {

// A printed chessboard: the number of inner corners (where four squares meet) across and down,
// as OpenCV counts them, and the side of one square.
struct ChessboardSpec {
    cv::Size innerCorners{9, 6};
    double squareMetres = 0.025;
};

// What became of one pair. The corners are kept (also for a rejected pair, where found) so that a
// user interface can draw them; right corners are in the same physical order as the left ones.
struct PairOutcome {
    std::string name;  // "01", "chair01", or what the caller called a live pair
    std::string left;  // file paths; empty for images given in memory
    std::string right;
    ImageSize imageSize;
    std::vector<cv::Point2f> leftCorners;  // empty when the board was not found there
    std::vector<cv::Point2f> rightCorners;
    // The right image's corners came in the opposite order of the left's (a board that looks the
    // same turned by 180 degrees) and were reversed to match.
    bool reordered = false;
    bool used = false;
    std::string rejectedBecause; // empty for a pair that is used
    // Reprojection errors of this pair in the stereo calibration (pixels, RMS over its corners);
    // NaN for a pair that was not used.
    double rmsLeft = std::numeric_limits<double>::quiet_NaN();
    double rmsRight = std::numeric_limits<double>::quiet_NaN();
};

struct CalibrationOutcome {
    StereoCalibration calibration; // rectification computed, T in metres
    std::vector<PairOutcome> pairs;
    int usedPairs = 0;
    double rmsLeft = 0.0;   // each camera's own calibration (calibrateCamera), pixels
    double rmsRight = 0.0;
    double rmsStereo = 0.0; // the joint one (stereoCalibrate), pixels
    double baselineMetres = 0.0;
    // Mean |y_left - y_right| over the corners of the used pairs, raw and after rectification.
    double meanAbsDyBefore = 0.0;
    double meanAbsDyAfter = 0.0;
    ImageSize imageSize;
    // Which stereo refinement gave these figures: "fixed intrinsics" or "refined intrinsics".
    std::string stereoMode;
};

// Finds the board in both images (findChessboardCorners, refined with cornerSubPix) and checks
// that the pair can be used: the board in both images, one image size, and the corners of both in
// the same physical order (a board whose pattern is symmetric under a half turn is reversed in
// one image at times: that is detected from the rows and the sign of the disparity, and fixed).
// A pair that cannot be used says why in rejectedBecause.
PairOutcome detectChessboardPair(const cv::Mat &left, const cv::Mat &right, cv::Size innerCorners,
                                 const std::string &name = {});

// The board seen in a single image; empty when it is not found.
std::vector<cv::Point2f> findChessboard(const cv::Mat &image, cv::Size innerCorners);

// Calibrates from pairs already detected with detectChessboardPair (their images of one size):
// per-camera calibrateCamera, then stereoCalibrate, then the rectification. Fewer than three
// usable pairs is an error that names how many were usable and why the others were rejected.
std::expected<CalibrationOutcome, std::string> calibrateDetectedPairs(std::vector<PairOutcome> pairs,
                                                                      const ChessboardSpec &board);

// How many images of these pairs show the board (0 to twice the number of pairs).
int boardsFound(const std::vector<PairOutcome> &pairs);

// calibrateDetectedPairs, unless no board of the spec was found in any pair, which is an error
// that suggests a board size found in `sample` (a few of the images).
std::expected<CalibrationOutcome, std::string> calibrateDetections(std::vector<PairOutcome> detections,
                                                                   const ChessboardSpec &board,
                                                                   const std::vector<cv::Mat> &sample);

// For the message when a board size matched no image: a sentence suggesting another size that is
// found in one of these images, or empty when none is.
std::string boardSizeAdvice(const std::vector<cv::Mat> &images, cv::Size innerCorners);

} // namespace stereoavoid
