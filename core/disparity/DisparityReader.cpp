#include "core/disparity/DisparityReader.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>
#include <vector>

namespace stereoavoid {

namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::array<std::uint8_t, 8> kPngEnd{'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};

std::unexpected<std::string> failure(const std::string &name, const std::string &what)
{
    return std::unexpected(name + ": " + what);
}

bool startsWith(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> prefix)
{
    return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

bool endsWith(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> suffix)
{
    return bytes.size() >= suffix.size()
        && std::equal(suffix.begin(), suffix.end(), bytes.end() - static_cast<std::ptrdiff_t>(suffix.size()));
}

template <typename T>
void toPixels(const cv::Mat &stored, const DisparityEncoding &encoding, cv::Mat1f &pixels)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const double inverse = 1.0 / encoding.scale;
    for (int y = 0; y < stored.rows; ++y) {
        const T *in = stored.ptr<T>(y);
        float *out = pixels.ptr<float>(y);
        for (int x = 0; x < stored.cols; ++x) {
            const double value = static_cast<double>(in[x]);
            out[x] = (!std::isfinite(value) || value == encoding.invalidValue)
                ? nan
                : static_cast<float>(value * inverse);
        }
    }
}

} // namespace

std::expected<DisparityMap, std::string> decodeDisparityMap(std::span<const std::uint8_t> bytes,
                                                            const std::string &name,
                                                            const DisparityEncoding &encoding)
{
    if (!(encoding.scale > 0.0))
        return failure(name, "the disparity scale must be greater than 0");
    if (bytes.empty())
        return failure(name, "the file is empty");
    if (startsWith(bytes, kPngSignature) && !endsWith(bytes, kPngEnd))
        return failure(name, "truncated PNG (the file ends before its IEND chunk)");

    cv::Mat stored;
    try {
        const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<std::uint8_t *>(bytes.data()));
        stored = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &e) {
        return failure(name, "cannot be decoded as an image (" + e.msg + ")");
    }
    if (stored.empty())
        return failure(name, "not an image (expected an 8- or 16-bit PNG/PGM or a float PFM)");
    if (stored.channels() != 1)
        return failure(name, "has " + std::to_string(stored.channels())
                                 + " channels; a disparity map has exactly one");
    if (stored.cols < 3)
        return failure(name, "is " + std::to_string(stored.cols)
                                 + " pixels wide; the three windows need at least 3 columns");

    DisparityMap map;
    map.pixels.create(stored.rows, stored.cols);
    switch (stored.depth()) {
    case CV_8U: toPixels<std::uint8_t>(stored, encoding, map.pixels); break;
    case CV_16U: toPixels<std::uint16_t>(stored, encoding, map.pixels); break;
    case CV_16S: toPixels<std::int16_t>(stored, encoding, map.pixels); break;
    case CV_32F: toPixels<float>(stored, encoding, map.pixels); break;
    default:
        return failure(name, "unsupported pixel type (expected 8- or 16-bit integers or 32-bit float)");
    }
    return map;
}

std::expected<DisparityMap, std::string> readDisparityMap(const std::string &path,
                                                          const DisparityEncoding &encoding)
{
    std::error_code ec;
    const std::filesystem::path file(path);
    if (!std::filesystem::exists(file, ec))
        return failure(path, "no such file");
    if (std::filesystem::is_directory(file, ec))
        return failure(path, "is a directory, not a disparity map file");

    std::ifstream in(file, std::ios::binary);
    if (!in)
        return failure(path, "cannot be opened for reading");
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
        return failure(path, "read error");
    return decodeDisparityMap(bytes, path, encoding);
}

} // namespace stereoavoid
