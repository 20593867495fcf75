#pragma once

#include "core/calibration/StereoCalibration.h"

#include <opencv2/core.hpp>

#include <expected>
#include <optional>
#include <string>

namespace stereoavoid {

// Removes lens distortion and makes epipolar lines horizontal, with the pinhole model (K D R P)
// or, when the calibration has one, its own warp (Point Grey's B-splines). The fixed-point maps
// are computed once per calibration and image size; without a calibration, pairs pass through
// unchanged (they are taken to be rectified already).
class Rectifier
{
public:
    void setCalibration(std::optional<StereoCalibration> calibration);
    const std::optional<StereoCalibration> &calibration() const { return m_calibration; }

    // Errors: sizes differ, the calibration is for other images, or its warp cannot make maps.
    std::expected<void, std::string> rectify(const cv::Mat &rawLeft, const cv::Mat &rawRight, cv::Mat &left,
                                             cv::Mat &right);

private:
    std::optional<StereoCalibration> m_calibration;
    cv::Size m_mapSize;
    cv::Mat m_leftMap1, m_leftMap2, m_rightMap1, m_rightMap2;
};

} // namespace stereoavoid
