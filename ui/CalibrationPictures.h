#pragma once

#include "core/calibration/BoardCoverage.h"
#include "core/calibration/StereoCalibration.h"
#include "core/calibration/StereoCalibrator.h"

#include <opencv2/core.hpp>

#include <QImage>

namespace stereoavoid {

// The calibration wizard's pictures.

// The pair side by side, `width` wide, with the board's corners drawn (OpenCV's colours for a
// used board; red circles for corners found without a match). Null for images that are no pair.
QImage pairThumbnail(const cv::Mat &left, const cv::Mat &right, const PairOutcome &outcome, cv::Size innerCorners,
                     int width);

// The boards at the image's size: outlines filled faintly, corners as dots, left blue and right
// orange. Null without a used pair.
QImage coveragePicture(const BoardCoverage &coverage);

// The rectified pair side by side (BGR) with rows drawn across both every rowStep pixels:
// matching points lie on one row. Empty when the pair cannot be rectified with the calibration.
// OpenCV only, for CalibrationSession's worker.
cv::Mat rectifiedPreview(const StereoCalibration &calibration, const cv::Mat &left, const cv::Mat &right, int rowStep);

} // namespace stereoavoid
