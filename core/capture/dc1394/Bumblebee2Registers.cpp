#include "core/capture/dc1394/Bumblebee2Registers.h"

#include "core/capture/dc1394/Dc1394Log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace stereoavoid {

namespace {

// Point Grey registers, offsets from the IIDC command register base (PGR Digital Camera
// Register Reference).
constexpr std::uint64_t kPanRegister = 0x884;             // IIDC PAN: selects the stereo pair/order
constexpr std::uint64_t kImageDataFormatRegister = 0x1048; // PGR IMAGE_DATA_FORMAT: 16-bit byte order
constexpr std::uint32_t kPresence = 0x80000000u;           // bit 0 (IIDC numbering): the feature exists
// IMAGE_DATA_FORMAT with bit 31 clear: Point Grey's little-endian 16-bit order, the one its own
// stereo examples set and then read with the right camera in the first byte of each pixel.
constexpr std::uint32_t kPgrLittleEndian = 0x80000000u;
// Bit 31 set (0x80000001): IEEE-1394's big-endian order, which puts the left camera first.
constexpr std::uint32_t kBigEndianBit = 0x1u;
// PAN on, value 0: the default pair in its default order (right, left).
constexpr std::uint32_t kPanDefaultPair = 0x82000000u;
// IEEE-1394 isochronous cycles per second: one packet of a stream per cycle.
constexpr double kIsoCyclesPerSecond = 8000.0;

std::string hex32(std::uint32_t value)
{
    char text[16];
    std::snprintf(text, sizeof text, "0x%08x", value);
    return text;
}

// The packet size that carries one frame of `frameBytes` per 1/fps s: one packet per 125 us
// cycle, rounded up to the camera's unit and clamped to what it allows.
std::uint32_t packetBytesFor(std::size_t frameBytes, double fps, Dc1394PacketLimits limits)
{
    const std::uint32_t unit = std::max<std::uint32_t>(limits.unitBytes, 1);
    const std::uint32_t maxBytes = std::max(limits.maxBytes / unit * unit, unit);
    if (fps <= 0.0)
        return maxBytes;
    const double needed = std::ceil(double(frameBytes) * fps / kIsoCyclesPerSecond);
    const double units = std::ceil(needed / double(unit));
    if (units * unit >= double(maxBytes))
        return maxBytes;
    return std::max(static_cast<std::uint32_t>(units) * unit, unit);
}

} // namespace

Dc1394Result<Bumblebee2Format> configureBumblebee2(Dc1394Bus &bus, const Bumblebee2Options &options)
{
    auto tile = bus.readControlRegister(kPgrBayerTileMappingRegister);
    if (!tile)
        return std::unexpected(tile.error());
    const std::optional<BayerPattern> pattern = bayerPatternFromRegister(*tile);
    if (!pattern)
        return std::unexpected("unrecognised Bayer tile register 0x1040 value " + hex32(*tile));
    Bumblebee2Format format;
    format.sensor = *pattern;
    if (options.coding == Bumblebee2Coding::Colour) {
        if (*pattern == BayerPattern::Mono)
            qCInfo(lcDc1394) << "monochrome sensor (Bayer tile YYYY): capturing MONO16";
        else
            format.coding = Dc1394Coding::Raw16;
    }
    format.decode.pattern = format.coding == Dc1394Coding::Raw16 ? *pattern : BayerPattern::Mono;

    // The byte order decides which camera comes first in each pixel. It is asked for and read
    // back: some cameras ignore the write, and what the camera says it sends is what is decoded.
    bool leftFirst = false;
    if (auto order = bus.readControlRegister(kImageDataFormatRegister); order && (*order & kPresence)) {
        if (auto written = bus.writeControlRegister(kImageDataFormatRegister, kPgrLittleEndian); !written)
            return std::unexpected(written.error());
        auto readBack = bus.readControlRegister(kImageDataFormatRegister);
        if (!readBack)
            return std::unexpected(readBack.error());
        leftFirst = (*readBack & kBigEndianBit) != 0;
        if (*readBack != kPgrLittleEndian) {
            qCWarning(lcDc1394).noquote() << "IMAGE_DATA_FORMAT (0x1048) reads" << QString::fromStdString(hex32(*readBack))
                                          << "after" << QString::fromStdString(hex32(kPgrLittleEndian)) << "was written:"
                                          << (leftFirst ? "big-endian, left camera first" : "little-endian, right camera first");
        }
    } else {
        qCWarning(lcDc1394) << "camera has no IMAGE_DATA_FORMAT register: taking the right camera to come first";
    }
    format.leftFirst = leftFirst;
    format.decode.swapLeftRight = options.swapLeftRight != leftFirst;
    if (auto pan = bus.readControlRegister(kPanRegister); pan && (*pan & kPresence)) {
        if (auto written = bus.writeControlRegister(kPanRegister, kPanDefaultPair); !written)
            return std::unexpected(written.error());
    }

    if (auto speed = bus.setIsoSpeed400(); !speed)
        return std::unexpected(speed.error());
    auto maxSize = bus.format7Mode3MaxImageSize();
    if (!maxSize)
        return std::unexpected(maxSize.error());
    if (maxSize->width == 0 || maxSize->height == 0 || maxSize->width > 8192 || maxSize->height > 8192)
        return std::unexpected("implausible Format7 mode 3 size " + std::to_string(maxSize->width) + "x"
                               + std::to_string(maxSize->height));
    format.size = cv::Size(static_cast<int>(maxSize->width), static_cast<int>(maxSize->height));
    if (auto mode = bus.setFormat7Mode3(format.coding, *maxSize, 0); !mode)
        return std::unexpected(mode.error());
    // The packet limits are known only once a coding and size are set, hence the second call.
    if (options.frameRate > 0.0) {
        auto limits = bus.format7Mode3PacketLimits();
        if (!limits)
            return std::unexpected(limits.error());
        const std::size_t frameBytes = std::size_t(maxSize->width) * std::size_t(maxSize->height) * 2;
        const std::uint32_t packet = packetBytesFor(frameBytes, options.frameRate, *limits);
        const double reachable = kIsoCyclesPerSecond * packet / double(frameBytes);
        if (reachable + 1e-9 < options.frameRate)
            qCWarning(lcDc1394) << "requested" << options.frameRate << "fps; ISO 400 carries at most" << reachable;
        if (auto mode = bus.setFormat7Mode3(format.coding, *maxSize, packet); !mode)
            return std::unexpected(mode.error());
    }
    return format;
}

} // namespace stereoavoid
