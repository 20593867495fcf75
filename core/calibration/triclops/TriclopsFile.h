#pragma once

#include "core/calibration/StereoCalibration.h"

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

} // namespace stereoavoid
