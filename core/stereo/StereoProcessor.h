#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/stereo/Rectifier.h"
#include "core/stereo/StereoMatcher.h"

#include <expected>
#include <optional>
#include <string>

namespace stereoavoid {

// One stereo frame after the vision module: the rectified pair as matched (at the processed size;
// grey for block matching), its disparity, and the full-size view of the left image, made on request.
struct StereoFrame {
    cv::Mat rectifiedLeft;
    cv::Mat rectifiedRight;
    DisparityMap disparity;
    RectifiedView view;
    double rectifyMs = 0.0;
    double matchMs = 0.0;
};

// The paper's stereo vision module: rectification, then SAD (or semi-global) matching. Each image
// takes one pass to grey (block matching needs no colour) and one remap straight to the processed
// size; colour is rectified only when a view asks for it (StereoFrame::view).
class StereoProcessor
{
public:
    void setCalibration(std::optional<StereoCalibration> calibration) { m_rectifier.setCalibration(std::move(calibration)); }
    const std::optional<StereoCalibration> &calibration() const { return m_rectifier.calibration(); }
    // The calibration at the processed size of the last frame, when calibrated.
    const std::optional<StereoCalibration> &processedCalibration() const { return m_rectifier.processedCalibration(); }
    // 1, 2 or 4: match at 1/downscale of the camera's resolution. On error the factor stays.
    std::expected<void, std::string> setDownscale(int downscale) { return m_rectifier.setDownscale(downscale); }
    int downscale() const { return m_rectifier.downscale(); }
    std::expected<void, std::string> setMatcherParameters(const MatcherParameters &parameters)
    {
        return m_matcher.setParameters(parameters);
    }
    const MatcherParameters &matcherParameters() const { return m_matcher.parameters(); }

    std::expected<StereoFrame, std::string> process(const cv::Mat &rawLeft, const cv::Mat &rawRight);

private:
    Rectifier m_rectifier;
    StereoMatcher m_matcher;
    cv::Mat m_greyLeft, m_greyRight; // scratch, when a remap or a resize follows
};

} // namespace stereoavoid
