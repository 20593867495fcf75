// One Bumblebee2 frame (16-bit pixels, a byte of each camera) split into the left and right
// images and demosaiced, as the camera's reader does for every frame. The first three bytes
// choose the frame: its width and height, then the pattern, the demosaicing method and the byte
// order; the rest are the pixels.

#include "core/capture/dc1394/BumblebeeImage.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size < 3)
        return 0;
    const cv::Size frameSize(1 + data[0] % 64, 1 + data[1] % 48);
    constexpr BayerPattern kPatterns[] = {BayerPattern::Mono, BayerPattern::RGGB, BayerPattern::GBRG,
                                          BayerPattern::GRBG, BayerPattern::BGGR};
    constexpr BayerMethod kMethods[] = {BayerMethod::Nearest, BayerMethod::Bilinear, BayerMethod::HqLinear};
    BumblebeeDecodeOptions options;
    options.pattern = kPatterns[data[2] % 5];
    options.method = kMethods[(data[2] / 5) % 3];
    options.swapLeftRight = (data[2] / 15) % 2 != 0;
    const std::span<const std::uint8_t> pixels(data + 3, size - 3);

    // As the reader does: the scratch and the images are kept from one frame to the next, and an
    // image still held by a consumer is never written into.
    BumblebeeScratch scratch;
    cv::Mat left, right;
    if (!decodeBumblebeeFrame(pixels, frameSize, options, scratch, left, right))
        return 0;
    const cv::Mat heldLeft = left, heldRight = right;
    const cv::Mat firstLeft = left.clone(), firstRight = right.clone();
    if (!decodeBumblebeeFrame(pixels, frameSize, options, scratch, left, right))
        return 0;
    if (left.data == heldLeft.data || right.data == heldRight.data) {
        std::fprintf(stderr, "a frame still held by a consumer was written into\n");
        std::abort();
    }
    if (cv::norm(left, firstLeft, cv::NORM_INF) != 0.0 || cv::norm(right, firstRight, cv::NORM_INF) != 0.0) {
        std::fprintf(stderr, "the same frame decoded twice gives other images\n");
        std::abort();
    }
    return 0;
}
