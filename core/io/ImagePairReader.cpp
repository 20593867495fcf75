#include "core/io/ImagePairReader.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <system_error>

namespace stereoavoid {

std::expected<cv::Mat, std::string> readImage(const std::string &path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        return std::unexpected(path + ": no such file");
    if (std::filesystem::is_directory(path, ec))
        return std::unexpected(path + ": is a directory, not an image");
    if (std::filesystem::file_size(path, ec) == 0)
        return std::unexpected(path + ": the file is empty");
    cv::Mat image;
    try {
        image = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &e) {
        return std::unexpected(path + ": cannot be decoded (" + e.msg + ")");
    }
    if (image.empty())
        return std::unexpected(path + ": not an image OpenCV can read");
    if (image.depth() != CV_8U) {
        // 16-bit camera images: keep the top 8 bits, which is what the matchers take.
        image.convertTo(image, CV_8U, 1.0 / 256.0);
    }
    if (image.channels() == 4)
        cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    return image;
}

std::expected<ImagePair, std::string> readImagePair(const std::string &leftPath, const std::string &rightPath)
{
    auto left = readImage(leftPath);
    if (!left)
        return std::unexpected(left.error());
    auto right = readImage(rightPath);
    if (!right)
        return std::unexpected(right.error());
    if (left->size() != right->size())
        return std::unexpected(rightPath + ": is " + std::to_string(right->cols) + "x" + std::to_string(right->rows)
                               + " but the left image " + leftPath + " is " + std::to_string(left->cols) + "x"
                               + std::to_string(left->rows));
    if (left->channels() != right->channels()) {
        // A grey and a colour image: match on grey.
        if (left->channels() == 3)
            cv::cvtColor(*left, *left, cv::COLOR_BGR2GRAY);
        if (right->channels() == 3)
            cv::cvtColor(*right, *right, cv::COLOR_BGR2GRAY);
    }
    return ImagePair{std::move(*left), std::move(*right)};
}

} // namespace stereoavoid
