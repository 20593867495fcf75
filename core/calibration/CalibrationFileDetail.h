#pragma once

// What the calibration format readers of core/calibration share: opening YAML/XML text as a
// FileStorage and reading checked values out of it. Internal to this module; no other module
// includes it.

#include "core/calibration/StereoCalibration.h"

#include <Eigen/Core>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <expected>
#include <filesystem>
#include <string>

namespace stereoavoid::calibration_detail {

template <typename T>
using Expected = std::expected<T, std::string>;

// "file: what", the form of every error.
std::unexpected<std::string> fail(const std::string &file, const std::string &what);

std::string matrixSizeText(int rows, int cols);

// ---- Text and storage ------------------------------------------------------------------------

// The file as a FileStorage: YAML with or without OpenCV's "%YAML:1.0" header and with
// indentless sequences (as ROS and BoofCV write it), XML or JSON. Errors say whether it is
// missing, a folder, unreadable, empty or not parsable (with the line of the file), or holds a
// whole number that does not fit in 32 bits (FileStorage would wrap it round silently).
Expected<cv::FileStorage> openStorage(const std::string &file);

// FileNode::operator[] asserts on non-maps: look children up safely.
cv::FileNode child(const cv::FileNode &node, const char *key);
bool has(const cv::FileNode &node, const char *key);

Expected<double> number(const cv::FileNode &node, const std::string &file, const std::string &key);
// A whole number in [low, high]; the error names the key and the range.
Expected<int> integer(const cv::FileNode &node, const std::string &file, const std::string &key, int low, int high);

// A dense matrix, either OpenCV's `!!opencv-matrix` {rows cols dt data} or ROS's {rows cols data};
// CV_64F, one channel, finite.
Expected<cv::Mat> denseMatrix(const cv::FileNode &root, const std::string &file, const char *key,
                              const std::string &expected);

template <int Rows, int Cols>
Expected<Eigen::Matrix<double, Rows, Cols>> fixedMatrix(const cv::FileNode &root, const std::string &file,
                                                        const char *key)
{
    const std::string expected = matrixSizeText(Rows, Cols);
    auto m = denseMatrix(root, file, key, expected);
    if (!m)
        return std::unexpected(m.error());
    // A vector may be stored as a row or as a column.
    const bool vector = Cols == 1 && m->rows == 1 && m->cols == Rows;
    if (!vector && (m->rows != Rows || m->cols != Cols))
        return fail(file, std::string("'") + key + "' must be " + expected + ", it is " + matrixSizeText(m->rows, m->cols));
    Eigen::Matrix<double, Rows, Cols> out;
    cv::cv2eigen(vector ? m->reshape(1, Rows) : *m, out);
    return out;
}

// Distortion coefficients in OpenCV order: a row or a column of 0, 4, 5, 8, 12 or 14 values.
Expected<Eigen::VectorXd> distortion(const cv::FileNode &root, const std::string &file, const char *key);

// image_width and image_height, or imageSize / image_size as [width, height]; 0x0 when absent.
Expected<ImageSize> imageSizeIn(const cv::FileNode &root, const std::string &file);

// ---- Checks and derived values ---------------------------------------------------------------

Expected<void> checkCameraMatrix(const Eigen::Matrix3d &k, const std::string &file, const std::string &key);
Expected<void> checkRotation(const Eigen::Matrix3d &r, const std::string &file, const std::string &key);

// Q as cv::stereoRectify defines it for a horizontal pair, from the rectified projections.
Eigen::Matrix4d disparityToDepth(const Eigen::Matrix<double, 3, 4> &p1, const Eigen::Matrix<double, 3, 4> &p2);

// ---- Files of a pair -------------------------------------------------------------------------

// Replaces the last `from` in the file name (not the folder) with `to`; empty when it has none.
std::string sibling(const std::filesystem::path &file, const std::string &from, const std::string &to);

std::string fileName(const std::string &path);

// The source of a calibration read from two files: "named (with other's file name)".
std::string besideName(const std::string &named, const std::string &other);

} // namespace stereoavoid::calibration_detail
