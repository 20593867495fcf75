#include "core/disparity/DisparityReader.h"

#include "core/base/SizeText.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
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
            const float d = static_cast<float>(value * inverse);
            // A negative PFM value would otherwise count as a valid, very far disparity.
            out[x] = (!std::isfinite(value) || value == encoding.invalidValue || !std::isfinite(d)
                      || d < encoding.minDisparity)
                ? nan
                : d;
        }
    }
}

// A binary PGM's header gives its size; its data is checked to be all there before OpenCV
// allocates for it (it would read a short file as an empty image, or a huge header as gigabytes).
std::expected<void, std::string> checkBinaryPgm(std::span<const std::uint8_t> bytes, const std::string &name)
{
    std::size_t at = 2;
    long long fields[3] = {0, 0, 0}; // width, height, largest value
    for (long long &field : fields) {
        for (;;) {
            while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at])))
                ++at;
            if (at >= bytes.size() || bytes[at] != '#')
                break;
            while (at < bytes.size() && bytes[at] != '\n')
                ++at;
        }
        const char *begin = reinterpret_cast<const char *>(bytes.data()) + at;
        const char *end = reinterpret_cast<const char *>(bytes.data()) + bytes.size();
        const auto [ptr, ec] = std::from_chars(begin, end, field);
        if (ec != std::errc() || ptr == begin)
            return std::unexpected(name + ": PGM header has no valid width, height and largest value");
        at += static_cast<std::size_t>(ptr - begin);
    }
    const auto [width, height, largest] = fields;
    if (width <= 0 || height <= 0 || width > kLargestImageSide || height > kLargestImageSide || largest <= 0
        || largest > 65535)
        return std::unexpected(name + ": PGM header " + std::to_string(width) + "x" + std::to_string(height) + ", largest value "
                               + std::to_string(largest) + ", is out of range (sides 1 to "
                               + std::to_string(kLargestImageSide) + ", largest value 1 to 65535)");
    ++at; // the single white-space character that ends the header
    const std::size_t needed = static_cast<std::size_t>(width * height) * (largest > 255 ? 2 : 1);
    const std::size_t data = bytes.size() - std::min(at, bytes.size());
    if (data < needed)
        return std::unexpected(name + ": truncated PGM (" + std::to_string(data) + " bytes of data, "
                               + std::to_string(needed) + " needed)");
    return {};
}

bool isPfm(std::span<const std::uint8_t> bytes)
{
    return bytes.size() >= 3 && bytes[0] == 'P' && (bytes[1] == 'f' || bytes[1] == 'F')
        && std::isspace(static_cast<unsigned char>(bytes[2]));
}

// PFM values as stored (SPEC 3): OpenCV's decoder multiplies them by the header's scale, which
// Middlebury 2014 sets to -0.003922 (1/255). Only the scale's sign is read: negative is
// little-endian. Rows are stored bottom to top.
std::expected<cv::Mat, std::string> decodePfm(std::span<const std::uint8_t> bytes, const std::string &name)
{
    std::size_t at = 2;
    const auto token = [&]() {
        while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at])))
            ++at;
        std::string text;
        while (at < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[at])) && text.size() < 32)
            text += static_cast<char>(bytes[at++]);
        return text;
    };
    const int channels = bytes[1] == 'F' ? 3 : 1;
    const std::string w = token(), h = token(), scaleText = token();
    char *end = nullptr;
    const long width = std::strtol(w.c_str(), &end, 10);
    const bool widthOk = !w.empty() && *end == '\0';
    const long height = std::strtol(h.c_str(), &end, 10);
    const bool heightOk = !h.empty() && *end == '\0';
    const double scale = std::strtod(scaleText.c_str(), &end);
    const bool scaleOk = !scaleText.empty() && *end == '\0' && std::isfinite(scale) && scale != 0.0;
    if (!widthOk || !heightOk || width <= 0 || height <= 0 || width > kLargestImageSide || height > kLargestImageSide)
        return std::unexpected(name + ": PFM header has no valid width and height");
    if (!scaleOk)
        return std::unexpected(name + ": PFM header has no valid scale (its sign gives the byte order)");
    if (channels != 1)
        return std::unexpected(name + ": has 3 channels; a disparity map has exactly one");
    ++at; // the single white-space character that ends the header
    const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (at > bytes.size() || bytes.size() - at < count * 4)
        return std::unexpected(name + ": truncated PFM (" + std::to_string(bytes.size() - std::min(at, bytes.size()))
                               + " bytes of data, " + std::to_string(count * 4) + " needed)");
    const bool little = scale < 0.0;
    cv::Mat1f out(static_cast<int>(height), static_cast<int>(width));
    const std::uint8_t *data = bytes.data() + at;
    for (int y = 0; y < out.rows; ++y) {
        float *row = out.ptr<float>(out.rows - 1 - y);
        for (int x = 0; x < out.cols; ++x, data += 4) {
            const std::uint32_t word = little
                ? std::uint32_t(data[0]) | std::uint32_t(data[1]) << 8 | std::uint32_t(data[2]) << 16 | std::uint32_t(data[3]) << 24
                : std::uint32_t(data[3]) | std::uint32_t(data[2]) << 8 | std::uint32_t(data[1]) << 16 | std::uint32_t(data[0]) << 24;
            std::memcpy(&row[x], &word, sizeof(float));
        }
    }
    return cv::Mat(out);
}

} // namespace

std::expected<DisparityMap, std::string> decodeDisparityMap(std::span<const std::uint8_t> bytes,
                                                            const std::string &name,
                                                            const DisparityEncoding &encoding)
{
    if (!(encoding.scale > 0.0))
        return failure(name, "the disparity scale must be greater than 0");
    if (!std::isfinite(encoding.minDisparity))
        return failure(name, "the minimum disparity must be a finite number");
    if (bytes.empty())
        return failure(name, "the file is empty");
    if (startsWith(bytes, kPngSignature) && !endsWith(bytes, kPngEnd))
        return failure(name, "truncated PNG (the file ends before its IEND chunk)");

    if (bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] == '5' && std::isspace(static_cast<unsigned char>(bytes[2]))) {
        if (auto pgm = checkBinaryPgm(bytes, name); !pgm)
            return std::unexpected(pgm.error());
    }

    cv::Mat stored;
    if (isPfm(bytes)) {
        auto pfm = decodePfm(bytes, name);
        if (!pfm)
            return std::unexpected(pfm.error());
        stored = *pfm;
    } else try {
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
