#pragma once

// ROS camera_info stereo pairs: left.yaml and right.yaml of a rectified pair, each with its
// camera, distortion, rectification and projection matrices. Internal to core/calibration:
// readCalibration recognises the format and calls these.

#include "core/calibration/CalibrationFileDetail.h"

#include <string>

namespace stereoavoid::calibration_detail {

// camera_matrix and projection_matrix.
bool isRosCameraInfo(const cv::FileNode &root);

// The pair of leftFile and rightFile; `named` is the one the user gave, for the source and the
// errors.
Expected<StereoCalibration> readRosCameraInfo(const std::string &leftFile, const std::string &rightFile,
                                              const std::string &named);

// The pair of `named` and the file beside it with left <-> right (or Left <-> Right) in its name.
Expected<StereoCalibration> readRosCameraInfoPair(const std::string &named);

} // namespace stereoavoid::calibration_detail
