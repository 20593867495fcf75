#include "ui/ImageConversion.h"

#include <opencv2/imgproc.hpp>

namespace stereoavoid {

QImage toQImage(const cv::Mat &image)
{
    if (image.empty() || image.depth() != CV_8U)
        return {};
    if (image.channels() == 1) {
        QImage out(image.cols, image.rows, QImage::Format_Grayscale8);
        cv::Mat view(image.rows, image.cols, CV_8UC1, out.bits(), static_cast<std::size_t>(out.bytesPerLine()));
        image.copyTo(view);
        return out;
    }
    QImage out(image.cols, image.rows, QImage::Format_RGB888);
    cv::Mat view(image.rows, image.cols, CV_8UC3, out.bits(), static_cast<std::size_t>(out.bytesPerLine()));
    cv::cvtColor(image, view, image.channels() == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB);
    return out;
}

} // namespace stereoavoid
