#pragma once

#include "core/disparity/DisparityEncoding.h"
#include "core/disparity/DisparityMap.h"

#include <cstdint>
#include <expected>
#include <span>
#include <string>

namespace stereoavoid {

// Reads an 8- or 16-bit PNG/PGM or a float PFM map. PFM values are taken as stored (the header's
// scale gives only the byte order by its sign) and its rows, stored bottom to top, are turned over.
// Whatever the format, a disparity below `encoding.minDisparity`, NaN or infinity is invalid.
// Errors name the file and what is wrong with it.
std::expected<DisparityMap, std::string> readDisparityMap(const std::string &path,
                                                          const DisparityEncoding &encoding);

// The same from the bytes of such a file; `name` is used in messages.
std::expected<DisparityMap, std::string> decodeDisparityMap(std::span<const std::uint8_t> bytes,
                                                            const std::string &name,
                                                            const DisparityEncoding &encoding);

} // namespace stereoavoid
