#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/stereo/MatcherParameters.h"
#include "core/stereo/sad/SadBlockMatcher.h"

#include <opencv2/calib3d.hpp>

#include <expected>
#include <string>

namespace stereoavoid {

// Dense disparity from a rectified pair with OpenCV's StereoBM (SAD block matching, the paper's
// method), StereoSGBM, or our SadBlockMatcher (StereoBM's rules without the blind band). Each
// matcher is created once and changed through its setters; scratch images are kept between frames.
class StereoMatcher
{
public:
    explicit StereoMatcher(const MatcherParameters &parameters = {});

    // Validates and applies; on error the previous parameters stay.
    std::expected<void, std::string> setParameters(const MatcherParameters &parameters);
    const MatcherParameters &parameters() const { return m_parameters; }

    // Left is the reference. 8-bit grey or BGR images of one size; block matching works on grey.
    // Disparity in pixels (OpenCV's fixed point / 16), NaN where nothing matched and in the
    // blind columns.
    std::expected<DisparityMap, std::string> compute(const cv::Mat &left, const cv::Mat &right);

    // The raw fixed-point output of the last compute (CV_16S, 1/16 px), for benchmarks.
    const cv::Mat &fixedPointDisparity() const { return m_fixedPoint; }

private:
    void applyToOpenCv(int channels);

    MatcherParameters m_parameters;
    cv::Ptr<cv::StereoBM> m_bm;
    cv::Ptr<cv::StereoSGBM> m_sgbm;
    SadBlockMatcher m_sad;
    int m_sgbmChannels = 0;
    cv::Mat m_greyLeft;
    cv::Mat m_greyRight;
    cv::Mat m_fixedPoint;
};

} // namespace stereoavoid
