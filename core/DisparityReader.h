#pragma once

#include "core/DisparityMap.h"

#include <cstdint>
#include <expected>
#include <span>
#include <string>

namespace stereoavoid {

// How stored values become pixels: d = stored / scale; `invalidValue` and any NaN or infinity
// mean "no disparity".
struct DisparityEncoding {
    double scale = 1.0;
    double invalidValue = 0.0;
};

// Reads an 8- or 16-bit PNG/PGM or a float PFM map (PFM rows are stored bottom to top; OpenCV's
// reader turns them over). Errors name the file and what is wrong with it.
std::expected<DisparityMap, std::string> readDisparityMap(const std::string &path,
                                                          const DisparityEncoding &encoding);

// The same from the bytes of such a file; `name` is used in messages.
std::expected<DisparityMap, std::string> decodeDisparityMap(std::span<const std::uint8_t> bytes,
                                                            const std::string &name,
                                                            const DisparityEncoding &encoding);

} // namespace stereoavoid
