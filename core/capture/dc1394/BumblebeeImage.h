#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace stereoavoid {

// The colour filter of a Point Grey sensor, as its register 0x1040 (BAYER_TILE_MAPPING) names
// it: four ASCII bytes, most significant first, 'YYYY' for a monochrome sensor.
enum class BayerPattern { Mono, RGGB, GBRG, GRBG, BGGR };

inline constexpr std::uint64_t kPgrBayerTileMappingRegister = 0x1040;

std::optional<BayerPattern> bayerPatternFromRegister(std::uint32_t value);
std::uint32_t bayerPatternRegisterValue(BayerPattern pattern);
std::string_view toString(BayerPattern pattern);

// libdc1394's demosaicing methods that suit a live stream (the slower ones add nothing for SAD).
enum class BayerMethod { Nearest, Bilinear, HqLinear };

// The smallest frame (per camera) each method decodes: one interpolated pixel inside the border
// libdc1394 leaves black. Smaller frames would make libdc1394 run past its buffers.
cv::Size bayerMinimumSize(BayerMethod method);
std::string_view toString(BayerMethod method);

struct BumblebeeDecodeOptions {
    BayerPattern pattern = BayerPattern::Mono; // Mono: MONO16 data, two grey images
    // In Point Grey's little-endian order the right camera is in the first byte of each 16-bit
    // pixel. Set this when the left one comes first (big-endian, or the user's swap).
    bool swapLeftRight = false;
    BayerMethod method = BayerMethod::Bilinear;
};

// Working memory kept by the caller between frames, so that decoding allocates nothing once
// the first frame has set the sizes.
struct BumblebeeScratch {
    std::vector<std::uint8_t> deinterlaced;
};

// Splits one Bumblebee2 frame of width x height 16-bit pixels (each holding one byte of each
// camera) into the left and right 8-bit images with dc1394_deinterlace_stereo, then demosaics
// each half on its own with dc1394_bayer_decoding_8bit: BGR for colour, grey for Mono. The edge
// pixels the demosaicing leaves black repeat their nearest interpolated neighbour. A colour frame
// smaller than bayerMinimumSize(method) is refused.
//
// `left` and `right` are reused when they already have the size and type and nobody else holds
// their pixels; a Mat still shared with a consumer is left alone and replaced by a new one, so a
// frame handed out earlier is never overwritten.
std::expected<void, std::string> decodeBumblebeeFrame(std::span<const std::uint8_t> interleaved, cv::Size size,
                                                      const BumblebeeDecodeOptions &options, BumblebeeScratch &scratch,
                                                      cv::Mat &left, cv::Mat &right);

} // namespace stereoavoid
