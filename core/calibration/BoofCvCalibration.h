#pragma once

// BoofCV's stereo.yaml: two pinhole_radial_tangential cameras and rightToLeft (translation in
// millimetres). Internal to core/calibration: readCalibration recognises the format and calls
// these.

#include "core/calibration/CalibrationFileDetail.h"

#include <string>

namespace stereoavoid::calibration_detail {

// rightToLeft and left.
bool isBoofCvCalibration(const cv::FileNode &root);

// Converted to OpenCV's convention: R_cv = R^T, T_cv = -R^T T, in metres.
Expected<StereoCalibration> readBoofCvCalibration(const std::string &file, const cv::FileNode &root);

} // namespace stereoavoid::calibration_detail
