#include "core/capture/dc1394/BumblebeeImage.h"

#include "core/base/SizeText.h"

#include <dc1394/conversions.h>
#include <dc1394/utils.h>

#include <cstring>
#include <limits>

namespace stereoavoid {

namespace {

constexpr std::uint32_t fourCc(char a, char b, char c, char d)
{
    return (std::uint32_t(std::uint8_t(a)) << 24) | (std::uint32_t(std::uint8_t(b)) << 16)
        | (std::uint32_t(std::uint8_t(c)) << 8) | std::uint32_t(std::uint8_t(d));
}

// dc1394_bayer_decoding_8bit writes R, G, B. Decoding with red and blue exchanged in the tile
// gives B, G, R for the same mosaic (every supported method treats red and blue alike), so the
// output is OpenCV's BGR without a conversion pass.
dc1394color_filter_t tileForBgr(BayerPattern pattern)
{
    switch (pattern) {
    case BayerPattern::RGGB: return DC1394_COLOR_FILTER_BGGR;
    case BayerPattern::BGGR: return DC1394_COLOR_FILTER_RGGB;
    case BayerPattern::GBRG: return DC1394_COLOR_FILTER_GRBG;
    case BayerPattern::GRBG: return DC1394_COLOR_FILTER_GBRG;
    case BayerPattern::Mono: break;
    }
    return DC1394_COLOR_FILTER_RGGB;
}

dc1394bayer_method_t toLibMethod(BayerMethod method)
{
    switch (method) {
    case BayerMethod::Nearest: return DC1394_BAYER_METHOD_NEAREST;
    case BayerMethod::Bilinear: return DC1394_BAYER_METHOD_BILINEAR;
    case BayerMethod::HqLinear: return DC1394_BAYER_METHOD_HQLINEAR;
    }
    return DC1394_BAYER_METHOD_BILINEAR;
}

// Keeps the Mat's buffer when it is ours alone and already the right shape.
void prepare(cv::Mat &image, cv::Size size, int type)
{
    if (image.u && image.u->refcount > 1)
        image.release();
    if (!image.isContinuous())
        image.release();
    image.create(size, type);
}

// libdc1394 leaves the rows and columns it cannot interpolate black: nearest the last row and
// column, bilinear one pixel all round, HQ-linear two. Black edges would give the matcher
// false texture, so they take the nearest interpolated pixel instead.
struct Border {
    int top, bottom, left, right;
};

Border clearedBorder(BayerMethod method)
{
    switch (method) {
    case BayerMethod::Nearest: return {0, 1, 0, 1};
    case BayerMethod::Bilinear: return {1, 1, 1, 1};
    case BayerMethod::HqLinear: return {2, 2, 2, 2};
    }
    return {2, 2, 2, 2};
}

void replicateBorder(cv::Mat &image, Border border)
{
    const int rows = image.rows;
    const int cols = image.cols;
    if (rows <= border.top + border.bottom || cols <= border.left + border.right)
        return;
    const std::size_t pixelBytes = image.elemSize();
    for (int y = border.top; y < rows - border.bottom; ++y) {
        std::uint8_t *row = image.ptr<std::uint8_t>(y);
        for (int x = 0; x < border.left; ++x)
            std::memcpy(row + x * pixelBytes, row + border.left * pixelBytes, pixelBytes);
        for (int x = cols - border.right; x < cols; ++x)
            std::memcpy(row + x * pixelBytes, row + (cols - border.right - 1) * pixelBytes, pixelBytes);
    }
    const std::size_t rowBytes = std::size_t(cols) * pixelBytes;
    for (int y = 0; y < border.top; ++y)
        std::memcpy(image.ptr(y), image.ptr(border.top), rowBytes);
    for (int y = rows - border.bottom; y < rows; ++y)
        std::memcpy(image.ptr(y), image.ptr(rows - border.bottom - 1), rowBytes);
}

} // namespace

cv::Size bayerMinimumSize(BayerMethod method)
{
    // libdc1394 2.2 walks the columns and rows inside the border it leaves black: with no column
    // inside, a row's pointers drift past the buffer; with fewer rows than the border, the row
    // loop runs on through the heap. Below these sizes every pixel is border anyway.
    switch (method) {
    case BayerMethod::Nearest: return {2, 2};
    case BayerMethod::Bilinear: return {3, 3};
    case BayerMethod::HqLinear: return {5, 5};
    }
    return {5, 5};
}

std::string_view toString(BayerMethod method)
{
    switch (method) {
    case BayerMethod::Nearest: return "nearest";
    case BayerMethod::Bilinear: return "bilinear";
    case BayerMethod::HqLinear: return "HQ linear";
    }
    return "unknown";
}

std::optional<BayerPattern> bayerPatternFromRegister(std::uint32_t value)
{
    switch (value) {
    case fourCc('Y', 'Y', 'Y', 'Y'): return BayerPattern::Mono;
    case fourCc('R', 'G', 'G', 'B'): return BayerPattern::RGGB;
    case fourCc('G', 'B', 'R', 'G'): return BayerPattern::GBRG;
    case fourCc('G', 'R', 'B', 'G'): return BayerPattern::GRBG;
    case fourCc('B', 'G', 'G', 'R'): return BayerPattern::BGGR;
    default: return std::nullopt;
    }
}

std::uint32_t bayerPatternRegisterValue(BayerPattern pattern)
{
    switch (pattern) {
    case BayerPattern::Mono: return fourCc('Y', 'Y', 'Y', 'Y');
    case BayerPattern::RGGB: return fourCc('R', 'G', 'G', 'B');
    case BayerPattern::GBRG: return fourCc('G', 'B', 'R', 'G');
    case BayerPattern::GRBG: return fourCc('G', 'R', 'B', 'G');
    case BayerPattern::BGGR: return fourCc('B', 'G', 'G', 'R');
    }
    return 0;
}

std::string_view toString(BayerPattern pattern)
{
    switch (pattern) {
    case BayerPattern::Mono: return "YYYY";
    case BayerPattern::RGGB: return "RGGB";
    case BayerPattern::GBRG: return "GBRG";
    case BayerPattern::GRBG: return "GRBG";
    case BayerPattern::BGGR: return "BGGR";
    }
    return "unknown";
}

std::expected<void, std::string> decodeBumblebeeFrame(std::span<const std::uint8_t> interleaved, cv::Size size,
                                                      const BumblebeeDecodeOptions &options, BumblebeeScratch &scratch,
                                                      cv::Mat &left, cv::Mat &right)
{
    if (size.width <= 0 || size.height <= 0)
        return std::unexpected(std::string("Bumblebee2 frame of no size"));
    const auto width = static_cast<std::uint32_t>(size.width);
    const auto height = static_cast<std::uint32_t>(size.height);
    const std::size_t pixels = std::size_t(width) * height;
    if (interleaved.size() < 2 * pixels) {
        return std::unexpected("Bumblebee2 frame of " + std::to_string(interleaved.size()) + " bytes, expected "
                               + std::to_string(2 * pixels) + " for " + std::to_string(width) + "x"
                               + std::to_string(height) + " 16-bit pixels");
    }
    // libdc1394 indexes the frame with int: 2 bytes a pixel to de-interlace, 3 to demosaic.
    if (3 * pixels > std::size_t(std::numeric_limits<int>::max()))
        return std::unexpected("Bumblebee2 frame of " + sizeText(size) + " pixels is larger than libdc1394 can index");
    if (options.pattern != BayerPattern::Mono) {
        const cv::Size minimum = bayerMinimumSize(options.method);
        if (size.width < minimum.width || size.height < minimum.height) {
            return std::unexpected("Bumblebee2 colour frame of " + sizeText(size) + " pixels is smaller than the "
                                   + sizeText(minimum) + " that " + std::string(toString(options.method))
                                   + " demosaicing needs");
        }
    }

    scratch.deinterlaced.resize(2 * pixels);
    // The library takes a non-const source but only reads it. It treats the frame as a byte
    // image 2*height rows of `width` bytes: even bytes go to the first half, odd to the second.
    dc1394_deinterlace_stereo(const_cast<std::uint8_t *>(interleaved.data()), scratch.deinterlaced.data(), width,
                              2 * height);
    const std::uint8_t *first = scratch.deinterlaced.data();
    const std::uint8_t *second = first + pixels;
    const std::uint8_t *leftBytes = options.swapLeftRight ? first : second;
    const std::uint8_t *rightBytes = options.swapLeftRight ? second : first;

    if (options.pattern == BayerPattern::Mono) {
        prepare(left, size, CV_8UC1);
        prepare(right, size, CV_8UC1);
        std::memcpy(left.data, leftBytes, pixels);
        std::memcpy(right.data, rightBytes, pixels);
        return {};
    }

    prepare(left, size, CV_8UC3);
    prepare(right, size, CV_8UC3);
    const dc1394color_filter_t tile = tileForBgr(options.pattern);
    const dc1394bayer_method_t method = toLibMethod(options.method);
    // One call per half: demosaicing the stacked pair would blend the last row of one camera
    // into the first row of the other.
    for (auto [bytes, out] : {std::pair{leftBytes, &left}, std::pair{rightBytes, &right}}) {
        const dc1394error_t error = dc1394_bayer_decoding_8bit(bytes, out->data, width, height, tile, method);
        if (error != DC1394_SUCCESS)
            return std::unexpected(std::string("demosaicing failed: ") + dc1394_error_get_string(error));
        replicateBorder(*out, clearedBorder(options.method));
    }
    return {};
}

} // namespace stereoavoid
