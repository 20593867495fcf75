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
    cv::Mat left = rawLeft, right = rawRight;
    const MatcherKind kind = m_matcher.parameters().kind;
    if ((kind == MatcherKind::BlockMatching || kind == MatcherKind::Sad) && rawLeft.channels() == 3
        && rawRight.channels() == 3) {
        // Passed through (uncalibrated, factor 1), the grey images are the frame's own: new ones,
        // never the scratch reused by the next frame. Otherwise the scratch feeds the one remap.
        const bool passedThrough = !m_rectifier.calibration() && m_rectifier.downscale() == 1;
        cv::Mat ownLeft, ownRight;
        cv::Mat &greyLeft = passedThrough ? ownLeft : m_greyLeft;
        cv::Mat &greyRight = passedThrough ? ownRight : m_greyRight;
        cv::cvtColor(rawLeft, greyLeft, cv::COLOR_BGR2GRAY);
        cv::cvtColor(rawRight, greyRight, cv::COLOR_BGR2GRAY);
        left = greyLeft;
        right = greyRight;
    }
    if (auto rectified = m_rectifier.rectify(left, right, frame.rectifiedLeft, frame.rectifiedRight); !rectified)
        return std::unexpected(rectified.error());
    // The view shows the matched image itself when it is the full-size one of the camera's colours.
    const bool matchedIsView = m_rectifier.downscale() == 1 && frame.rectifiedLeft.channels() == rawLeft.channels();
    frame.view = matchedIsView ? RectifiedView(frame.rectifiedLeft, nullptr) : m_rectifier.viewOf(rawLeft);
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
