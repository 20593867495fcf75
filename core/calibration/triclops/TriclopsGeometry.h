#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/calibration/triclops/TriclopsFile.h"

#include <expected>
#include <string>

namespace stereoavoid {

// The geometry for depth and T in metres of already-rectified Triclops images of the given size:
// a rectified pinhole with K from the focal length and centre, no distortion, R identity,
// T = (-B, 0, 0), P1 P2 Q to match. It says nothing about raw images (their rectification is in
// the B-spline warps, not in a pinhole model). Errors when the camera is not a horizontal pair or
// the frames do not have the sensor's aspect ratio.
std::expected<StereoCalibration, std::string> triclopsRectifiedGeometry(const TriclopsCalibration &calibration,
                                                                        ImageSize frames);

} // namespace stereoavoid
