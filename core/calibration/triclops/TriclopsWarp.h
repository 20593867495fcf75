#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/calibration/triclops/TriclopsFile.h"

#include <array>
#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

// ---- The B-spline warps ----------------------------------------------------------------------

// The four cubic B-spline basis functions that are non-zero at a parameter: the index of the
// first and their weights, which sum to 1.
struct CubicSplineWeights {
    int first = 0;
    std::array<double, 4> weights{};
};

// Cox-de Boor on a knot vector of n + 4 non-decreasing knots (n functions), u clamped to the
// domain [knots[3], knots[n]]. At the domain's end the last function is 1, as at its start the
// first: the surface passes through its corner coefficients.
CubicSplineWeights cubicSplineWeights(const std::vector<double> &knots, double u);

// Whether a warp can be evaluated: at least 4 x 4 coefficients, as many as NumberCoefs says,
// knots = coefficients + 4 in each direction, non-decreasing and clamped over [0, 1]. Errors name
// the file and the warp.
std::expected<void, std::string> checkTriclopsWarp(const TriclopsWarp &warp, const std::string &file);

// The warp at normalised (u, v), each clamped to [0, 1]: the sum over i, j of coefficient(i, j)
// Bx_i(u) By_j(v). The warp must pass checkTriclopsWarp.
double evaluateTriclopsWarp(const TriclopsWarp &warp, double u, double v);

enum class TriclopsWarpDirection {
    RectifiedToRaw, // the forward warps (Warp): for each rectified pixel the raw one, to rectify
    RawToRectified, // the inverse warps (IWarp): for each raw pixel the rectified one
};

// Maps for frames of `size` (the sensor's aspect ratio; raw and rectified have the same size):
// for each pixel the position in pixels in the other image. Pixel centres are normalised,
// u = (x + 0.5) / width, and back, x = U width - 0.5. Errors name the file and the camera or
// warp, or the size.
std::expected<RectificationMaps, std::string> triclopsWarpMaps(const TriclopsCalibration &calibration,
                                                               const TriclopsCamera &camera, ImageSize size,
                                                               TriclopsWarpDirection direction);

// The full calibration of RAW frames of the sensor's size: the rectified geometry above (depth
// and T in metres) with the forward warps of both cameras as its rectification. `fileText` is
// the file as read, kept for writeCalibration. Errors name the file and the camera or warp: a
// camera or warp missing, knots that do not fit the coefficients.
std::expected<StereoCalibration, std::string> triclopsRawCalibration(const TriclopsCalibration &calibration,
                                                                     std::string fileText);

} // namespace stereoavoid
