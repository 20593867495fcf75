#include "core/stereo/StereoProcessor.h"

#include "core/base/Stopwatch.h"

#include <opencv2/imgproc.hpp>

#include <chrono>

namespace stereoavoid {

std::expected<StereoFrame, std::string> StereoProcessor::process(const cv::Mat &rawLeft, const cv::Mat &rawRight)
{
    StereoFrame frame;
    auto start = std::chrono::steady_clock::now();
    // Block matching works on grey: converting before rectifying remaps a third of the bytes.
    const cv::Mat *left = &rawLeft, *right = &rawRight;
    const MatcherKind kind = m_matcher.parameters().kind;
    if ((kind == MatcherKind::BlockMatching || kind == MatcherKind::Sad) && rawLeft.channels() == 3
        && rawRight.channels() == 3) {
        cv::cvtColor(rawLeft, m_greyLeft, cv::COLOR_BGR2GRAY);
        cv::cvtColor(rawRight, m_greyRight, cv::COLOR_BGR2GRAY);
        left = &m_greyLeft;
        right = &m_greyRight;
    }
    if (auto rectified = m_rectifier.rectify(*left, *right, frame.rectifiedLeft, frame.rectifiedRight); !rectified)
        return std::unexpected(rectified.error());
    if (!m_rectifier.calibration() && left == &m_greyLeft) {
        // Passed through: the result must not share the scratch buffers reused next frame.
        frame.rectifiedLeft = m_greyLeft.clone();
        frame.rectifiedRight = m_greyRight.clone();
    }
    frame.rectifyMs = millisecondsSince(start);

    start = std::chrono::steady_clock::now();
    auto disparity = m_matcher.compute(frame.rectifiedLeft, frame.rectifiedRight);
    if (!disparity)
        return std::unexpected(disparity.error());
    frame.disparity = std::move(*disparity);
    frame.matchMs = millisecondsSince(start);
    return frame;
}

} // namespace stereoavoid
