#pragma once

#include "core/calibration/StereoCalibration.h"

#include <expected>
#include <string>

namespace stereoavoid {

// Reads a stereo calibration, recognising the format from the file:
//  - OpenCV FileStorage YAML/XML with M1 D1 M2 D2 R T (and image_width/image_height or
//    imageSize, and R1 R2 P1 P2 Q when present; computed otherwise). OpenCV's stereo_calib
//    sample writes intrinsics.yml and extrinsics.yml: either one may be named, the other is
//    read from beside it.
//  - a ROS camera_info pair: a folder holding left.yaml and right.yaml, or either file.
//  - BoofCV's stereo.yaml (rightToLeft, translation in millimetres), converted to OpenCV's
//    convention: R_cv = R^T, T_cv = -R^T T, in metres.
//  - Point Grey's Triclops factory calibration (a Bumblebee2's .cal text), recognised by its
//    content (or a .cal name): raw frames of the sensor's size are rectified with its B-spline
//    warps (StereoCalibration::warp), and its focal length, centre and baseline give the
//    rectified geometry (depth and T in metres).
// Errors name the file and what is missing or wrong. writeCalibration (CalibrationWriter.h)
// writes what this reads back.
std::expected<StereoCalibration, std::string> readCalibration(const std::string &path);

} // namespace stereoavoid
