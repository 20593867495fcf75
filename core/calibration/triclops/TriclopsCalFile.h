#pragma once

// Point Grey's Triclops factory calibration (a Bumblebee2's .cal text), as readCalibration
// recognises and reads it (the format itself is TriclopsFile.h). Internal to core/calibration.

#include "core/calibration/CalibrationFileDetail.h"

#include <string>

namespace stereoavoid::calibration_detail {

// Whether `text`, the whole of `file`, is Triclops text: by its content, or by a .cal name
// unless it is empty.
bool isTriclopsCalFile(const std::string &file, const std::string &text);

// Raw frames of the sensor's size rectified with its B-spline warps, keeping the text for
// writeCalibration.
Expected<StereoCalibration> readTriclopsCalFile(const std::string &file, std::string text);

} // namespace stereoavoid::calibration_detail
