#pragma once

#include "core/calibration/StereoCalibration.h"

#include <expected>
#include <string>

namespace stereoavoid {

// Writes OpenCV FileStorage YAML (M1 D1 M2 D2 R T R1 R2 P1 P2 Q, image_width, image_height)
// that readCalibration reads back; XML for a .xml name. A calibration with a warp is written as
// the text it was read from (a Triclops .cal), the only format that holds the warp.
std::expected<void, std::string> writeCalibration(const StereoCalibration &calibration, const std::string &path);

} // namespace stereoavoid
