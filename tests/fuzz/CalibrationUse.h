#pragma once

// What the program does with a calibration once it reads: rectification maps for frames of its
// size (where bad numbers bite), a rectified pair, and the geometry T in metres and the floor take
// from it.

#include "core/calibration/StereoCalibration.h"
#include "core/stereo/Rectifier.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace stereoavoid::fuzz {

inline void useCalibration(const StereoCalibration &calibration)
{
    ImageSize frames = calibration.imageSize;
    if (frames.width <= 0 || frames.height <= 0)
        frames = {640, 480}; // a size the calibration does not give: the sample's
    StereoCalibration used = calibration;
    // Maps cost as many pixels as the frames have: larger cameras are taken at a smaller size with
    // the same geometry (as --downscale does), so that an input takes milliseconds.
    constexpr double kMaxPixels = 160.0 * 120.0;
    const double pixels = double(frames.width) * double(frames.height);
    if (pixels > kMaxPixels) {
        const double k = std::sqrt(kMaxPixels / pixels);
        const ImageSize smaller{std::clamp(int(std::lround(frames.width * k)), 1, 640),
                                std::clamp(int(std::lround(frames.height * k)), 1, 640)};
        used = scaledCalibration(calibration, frames, smaller);
        frames = smaller;
    }

    cv::Mat1b left(frames.height, frames.width), right(frames.height, frames.width);
    cv::RNG rng(1); // a local generator: cv::theRNG() would carry state from one input to the next
    rng.fill(left, cv::RNG::UNIFORM, 0, 256);
    rng.fill(right, cv::RNG::UNIFORM, 0, 256);

    Rectifier rectifier;
    rectifier.setCalibration(used);
    cv::Mat rectifiedLeft, rectifiedRight;
    if (!rectifier.rectify(left, right, rectifiedLeft, rectifiedRight))
        return;
    (void)rectifier.viewOf(left).image();
    if (const auto &processed = rectifier.processedCalibration()) {
        (void)processed->focalLength();
        (void)processed->baseline();
        (void)processed->depthOf(64.0);
        (void)processed->disparityAt(0.5);
        (void)processed->reproject(frames.width / 2.0, frames.height / 2.0, 32.0);
        (void)floorGeometryOf(*processed, frames);
        (void)disparityAtDownscale(*processed, 0.5, 1);
        (void)depthAtDownscale(*processed, 120.0, 2);
    }
}

} // namespace stereoavoid::fuzz
