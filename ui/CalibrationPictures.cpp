#include "ui/CalibrationPictures.h"

#include "core/stereo/Rectifier.h"
#include "ui/ImageConversion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <QColor>
#include <QPainter>
#include <QPainterPath>

namespace stereoavoid {

QImage pairThumbnail(const cv::Mat &left, const cv::Mat &right, const PairOutcome &outcome, cv::Size innerCorners,
                     int width)
{
    if (left.empty() || right.empty() || left.size() != right.size())
        return {};
    const double scale = double(width) / (2.0 * left.cols);
    const auto small = [&](const cv::Mat &image, const std::vector<cv::Point2f> &corners) {
        cv::Mat out;
        cv::resize(image, out, cv::Size(), scale, scale, cv::INTER_AREA);
        if (out.channels() == 1)
            cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
        else if (out.channels() == 4)
            cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
        if (!corners.empty()) {
            std::vector<cv::Point2f> scaled;
            for (const cv::Point2f &c : corners)
                scaled.emplace_back(float(c.x * scale), float(c.y * scale));
            cv::drawChessboardCorners(out, innerCorners, scaled, outcome.used);
        }
        return out;
    };
    cv::Mat both;
    cv::hconcat(small(left, outcome.leftCorners), small(right, outcome.rightCorners), both);
    return toQImage(both);
}

QImage coveragePicture(const BoardCoverage &coverage)
{
    const ImageSize size = coverage.imageSize;
    if (size.width <= 0 || size.height <= 0)
        return {};
    QImage image(size.width, size.height, QImage::Format_RGB32);
    image.fill(QColor(30, 30, 30));
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    for (const BoardView &board : coverage.boards) {
        const QColor colour = board.left ? QColor(80, 200, 255) : QColor(255, 170, 60);
        QPainterPath path;
        path.moveTo(board.outline[0].x, board.outline[0].y);
        for (std::size_t k = 1; k < board.outline.size(); ++k)
            path.lineTo(board.outline[k].x, board.outline[k].y);
        path.closeSubpath();
        QColor fill = colour;
        fill.setAlpha(40);
        painter.fillPath(path, fill);
        painter.setPen(Qt::NoPen);
        painter.setBrush(colour);
        for (const cv::Point2f &c : board.corners)
            painter.drawEllipse(QPointF(c.x, c.y), 2.5, 2.5);
    }
    painter.end();
    return image;
}

cv::Mat rectifiedPreview(const StereoCalibration &calibration, const cv::Mat &left, const cv::Mat &right, int rowStep)
{
    Rectifier rectifier;
    rectifier.setCalibration(calibration);
    cv::Mat l, r;
    if (left.empty() || !rectifier.rectify(left, right, l, r))
        return {};
    cv::Mat both;
    cv::hconcat(l, r, both);
    if (both.channels() == 1)
        cv::cvtColor(both, both, cv::COLOR_GRAY2BGR);
    for (int y = rowStep / 2; y < both.rows; y += rowStep)
        cv::line(both, cv::Point(0, y), cv::Point(both.cols - 1, y), cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    return both;
}

} // namespace stereoavoid
