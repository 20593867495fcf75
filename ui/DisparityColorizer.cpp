#include "ui/DisparityColorizer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace stereoavoid {

DisparityColorizer::DisparityColorizer(double minDisparity, double maxDisparity)
    : m_min(minDisparity)
    , m_max(std::max(maxDisparity, minDisparity + 1.0))
{
}

QImage DisparityColorizer::colorize(const DisparityMap &map) const
{
    if (map.empty())
        return {};
    cv::Mat1b levels;
    const double alpha = 255.0 / (m_max - m_min);
    map.pixels.convertTo(levels, CV_8U, alpha, -m_min * alpha); // saturates outside the range
    cv::Mat3b bgr;
    cv::applyColorMap(levels, bgr, cv::COLORMAP_TURBO);
    const QColor invalid = invalidColor();
    bgr.setTo(cv::Scalar(invalid.blue(), invalid.green(), invalid.red()), ~map.validMask());

    QImage image(bgr.cols, bgr.rows, QImage::Format_RGB888);
    cv::Mat3b rgb(bgr.rows, bgr.cols, reinterpret_cast<cv::Vec3b *>(image.bits()), image.bytesPerLine());
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return image;
}

QColor DisparityColorizer::colorOf(double disparity) const
{
    const double level = std::clamp((disparity - m_min) * 255.0 / (m_max - m_min), 0.0, 255.0);
    cv::Mat1b one(1, 1, static_cast<uchar>(level));
    cv::Mat3b bgr;
    cv::applyColorMap(one, bgr, cv::COLORMAP_TURBO);
    const cv::Vec3b c = bgr(0, 0);
    return QColor(c[2], c[1], c[0]);
}

} // namespace stereoavoid
