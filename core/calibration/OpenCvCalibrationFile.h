#pragma once

// OpenCV FileStorage stereo calibrations, as stereo_calib and writeCalibration write them.
// Internal to core/calibration: readCalibration recognises the format and calls these.

#include "core/calibration/CalibrationFileDetail.h"

#include <string>

namespace stereoavoid::calibration_detail {

// M1 (the intrinsics) or R and T (the extrinsics).
bool isOpenCvCalibration(const cv::FileNode &root);

// M1 D1 M2 D2 R T, the image size, and R1 R2 P1 P2 Q when stored (computed otherwise) from
// `named`, already open as `namedStorage`. When it holds only one of intrinsics.yml and
// extrinsics.yml, the other is read from beside it.
Expected<StereoCalibration> readOpenCvCalibration(const std::string &named, const cv::FileStorage &namedStorage);

} // namespace stereoavoid::calibration_detail
