#pragma once

#include <opencv2/core.hpp>

#include <QImage>

namespace stereoavoid {

// An 8-bit grey or BGR cv::Mat as a QImage that owns its pixels (safe to keep after the Mat
// changes, and to build off the GUI thread).
QImage toQImage(const cv::Mat &image);

} // namespace stereoavoid
