#include "core/calibration/BoardCoverage.h"

#include <opencv2/imgproc.hpp>

namespace stereoavoid {

namespace {

double share(const cv::Mat1b &mask)
{
    return mask.empty() ? 0.0 : double(cv::countNonZero(mask)) / double(mask.total());
}

} // namespace

BoardCoverage boardCoverage(std::span<const PairOutcome> pairs, cv::Size innerCorners)
{
    BoardCoverage coverage;
    for (const PairOutcome &p : pairs) {
        if (p.used) {
            coverage.imageSize = p.imageSize;
            break;
        }
    }
    const ImageSize size = coverage.imageSize;
    if (size.width <= 0 || size.height <= 0 || innerCorners.width < 2 || innerCorners.height < 2)
        return coverage;

    cv::Mat1b leftMask(size.height, size.width, uchar(0));
    cv::Mat1b rightMask(size.height, size.width, uchar(0));
    const std::size_t w = static_cast<std::size_t>(innerCorners.width);
    const std::size_t n = static_cast<std::size_t>(innerCorners.area());
    const auto add = [&](const std::vector<cv::Point2f> &corners, bool left) {
        if (corners.size() != n)
            return;
        BoardView view{left, corners, {corners[0], corners[w - 1], corners[n - 1], corners[n - w]}};
        std::vector<cv::Point> polygon;
        for (const cv::Point2f &c : view.outline)
            polygon.emplace_back(cvRound(c.x), cvRound(c.y));
        cv::fillPoly(left ? leftMask : rightMask, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
        coverage.boards.push_back(std::move(view));
    };
    for (const PairOutcome &p : pairs) {
        if (!p.used || !(p.imageSize == size))
            continue;
        add(p.leftCorners, true);
        add(p.rightCorners, false);
    }
    coverage.leftShare = share(leftMask);
    coverage.rightShare = share(rightMask);
    return coverage;
}

} // namespace stereoavoid
