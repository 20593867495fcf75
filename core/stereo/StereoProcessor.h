#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/stereo/Rectifier.h"
#include "core/stereo/StereoMatcher.h"

#include <expected>
#include <optional>
#include <string>

namespace stereoavoid {

// One stereo frame after the vision module: the rectified pair (grey for block matching) and its
// disparity.
struct StereoFrame {
    cv::Mat rectifiedLeft;
    cv::Mat rectifiedRight;
    DisparityMap disparity;
    double rectifyMs = 0.0;
    double matchMs = 0.0;
};

// The paper's stereo vision module: rectification, then SAD (or semi-global) matching.
class StereoProcessor
{
public:
    void setCalibration(std::optional<StereoCalibration> calibration) { m_rectifier.setCalibration(std::move(calibration)); }
    const std::optional<StereoCalibration> &calibration() const { return m_rectifier.calibration(); }
    std::expected<void, std::string> setMatcherParameters(const MatcherParameters &parameters)
    {
        return m_matcher.setParameters(parameters);
    }
    const MatcherParameters &matcherParameters() const { return m_matcher.parameters(); }

    std::expected<StereoFrame, std::string> process(const cv::Mat &rawLeft, const cv::Mat &rawRight);

private:
    Rectifier m_rectifier;
    StereoMatcher m_matcher;
    cv::Mat m_greyLeft, m_greyRight;
};

} // namespace stereoavoid
