#pragma once

#include "core/Settings.h"
#include "core/StereoCalibration.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

// One camera of a Triclops calibration.
struct TriclopsCamera {
    int id = -1;
    std::string channel;                                // the colour channel it is read from
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); // in baselines from the reference camera
    double gain = 1.0;
    // Ids of its forward warps, which give for a rectified point the raw one (what cv::remap
    // needs), and of the inverse ones (raw to rectified).
    int warpX = -1;
    int warpY = -1;
    int inverseWarpX = -1;
    int inverseWarpY = -1;
};

// A rectification warp: one coordinate (normalised, 0..1 across the image) of a bicubic B-spline
// surface over normalised image coordinates (u, v), with clamped knot vectors (coefficientsX + 4
// and coefficientsY + 4 knots) and coefficientsX x coefficientsY coefficients.
struct TriclopsWarp {
    int id = -1;
    std::string description; // the comment line above it in the file ("Right forward X warp")
    std::vector<double> knotsX;
    std::vector<double> knotsY;
    int coefficientsX = 0;
    int coefficientsY = 0;
    // As stored: the x index outer, coefficient(i, j) = coefficients[i * coefficientsY + j]
    // (the first coefficientsY ones are those of the image's left edge, top to bottom).
    std::vector<double> coefficients;
};

// The stereo settings the Triclops SDK starts with, as the camera stores them. Disparities and
// mask sizes are in pixels at the processing resolution.
struct TriclopsStereoSettings {
    ImageSize resolution;  // processing resolution (the file says rows then columns)
    int minDisparity = 0;
    int maxDisparity = 0;  // the largest disparity searched, inclusive
    int stereoMaskSize = 0; // the correlation window's side
    int edgeMaskSize = 0;
    bool edgeCorrelation = false; // correlate edge images rather than intensities
    bool lowPass = false;
    bool rectify = false;
    bool doStereo = false;
    bool subpixel = false;
    bool textureValidation = false;
    double textureThreshold = 0.0;
    int textureMapping = 0; // the value written into pixels that fail it
    bool uniqueValidation = false;
    double uniqueThreshold = 0.0;
    int uniqueMapping = 0;
    bool surfaceValidation = false;
    int surfaceMapping = 0;
    double surfaceDifference = 0.0;
    int surfaceSize = 0;
};

// Point Grey's Triclops factory calibration (the ".cal" text a Bumblebee2 keeps in its memory).
// The geometry is that of the rectified images, normalised so that it holds at any resolution
// with the sensor's aspect ratio.
struct TriclopsCalibration {
    std::string source; // the file (or the name given for text read from a camera)
    std::string version;
    int buildNumber = 0;
    std::string product;
    std::uint32_t serialNumber = 0;
    std::string partId; // the model, e.g. BB2-08S2C-38
    std::string date;
    ImageSize sensorResolution; // the image size the geometry refers to
    std::string cameraConfiguration;

    // Normalised: the x focal length times the image width, and the y one times the height, give
    // pixels; the centre likewise.
    double focalLengthX = 0.0;
    double focalLengthY = 0.0;
    Eigen::Vector2d imageCentre = Eigen::Vector2d::Zero();
    double baselineMetres = 0.0;

    TriclopsStereoSettings stereo;
    std::vector<TriclopsCamera> cameras;
    std::vector<TriclopsWarp> warps;

    // Rectified focal length and centre in pixels of images of this width (or size).
    double focalLengthPixels(int width) const { return focalLengthX * width; }
    double focalLengthPixels() const { return focalLengthPixels(sensorResolution.width); }
    Eigen::Vector2d imageCentrePixels(ImageSize size) const
    {
        return {imageCentre.x() * size.width, imageCentre.y() * size.height};
    }
    // Triclops' reference camera is the right one, at position 0; the left one is a baseline to
    // its left. Null when the file has no such camera.
    const TriclopsCamera *rightCamera() const;
    const TriclopsCamera *leftCamera() const;
    const TriclopsWarp *warp(int id) const;
};

// Reads a Triclops calibration file. Errors name the file, and the line or the field at fault:
// unreadable, not a Triclops calibration, a value that is not a number, a field that is missing.
std::expected<TriclopsCalibration, std::string> readTriclopsCalibration(const std::string &path);
// The same on the text itself (as read from the camera's memory); `name` stands for the file in
// messages.
std::expected<TriclopsCalibration, std::string> parseTriclopsCalibration(const std::string &text,
                                                                         const std::string &name);

// The stored stereo settings as our matcher settings, on top of `base`: SAD block matching, the
// search range from the stored disparities (rounded up to a multiple of 16 so that it still
// reaches the largest one), the correlation mask as the block size (made odd), edge correlation
// as the x-Sobel pre-filter. Triclops' values are pixels at its processing resolution; give the
// width of the frames to be matched to scale them to it (0: keep the processing resolution's).
// Validation thresholds are left as in `base`: Triclops defines them differently.
Settings triclopsProfile(const TriclopsCalibration &calibration, const Settings &base, int frameWidth = 0);

// The geometry for depth and T in metres of already-rectified Triclops images of the given size:
// a rectified pinhole with K from the focal length and centre, no distortion, R identity,
// T = (-B, 0, 0), P1 P2 Q to match. It says nothing about raw images (their rectification is in
// the B-spline warps, not in a pinhole model). Errors when the camera is not a horizontal pair or
// the frames do not have the sensor's aspect ratio.
std::expected<StereoCalibration, std::string> triclopsRectifiedGeometry(const TriclopsCalibration &calibration,
                                                                        ImageSize frames);

// The full calibration of RAW frames of the sensor's size: the rectified geometry above (depth
// and T in metres) with the forward warps of both cameras as its rectification. `fileText` is
// the file as read, kept for writeCalibration. Errors name the file and the camera or warp: a
// camera or warp missing, knots that do not fit the coefficients.
std::expected<StereoCalibration, std::string> triclopsRawCalibration(const TriclopsCalibration &calibration,
                                                                     std::string fileText);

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

} // namespace stereoavoid
