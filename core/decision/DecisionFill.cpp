#include "core/decision/DecisionFill.h"

#include "core/base/EnumNames.h"

#include <algorithm>
#include <cstring>

namespace stereoavoid {

namespace {

constexpr EnumNameTable<FillMode, 3> kFillModes{{
    {FillMode::Off, "off"},
    {FillMode::Near, "near"},
    {FillMode::Far, "far"},
}};

// The next byte at or after `from` equal to `value`, or `end`; glibc's memchr scans a vector at a time.
int nextWith(const uchar *row, int from, int end, uchar value)
{
    if (from >= end)
        return end;
    const void *hit = std::memchr(row + from, value, std::size_t(end - from));
    return hit != nullptr ? int(static_cast<const uchar *>(hit) - row) : end;
}

} // namespace

std::string_view toString(FillMode mode) { return nameOfEnum(kFillModes, mode); }
std::optional<FillMode> fillModeFromString(std::string_view text) { return enumFromName(kFillModes, text); }

std::int64_t fillForDecision(const DisparityMap &raw, const FillParameters &parameters, DisparityMap &filled)
{
    raw.pixels.copyTo(filled.pixels); // into filled's own pixels when they have the size already
    filled.blindColumns = raw.blindColumns;
    if (parameters.mode == FillMode::Off || parameters.maxRun < 1 || raw.empty())
        return 0;

    const int width = raw.width();
    const int begin = std::clamp(raw.blindColumns, 0, width);
    const bool nearer = parameters.mode == FillMode::Near;
    cv::Mat1b valid(1, width); // one row's validity, as the map's own validMask (NaN is unequal to itself)
    std::int64_t count = 0;
    for (int y = 0; y < raw.height(); ++y) {
        const cv::Mat1f row = raw.pixels.row(y);
        cv::compare(row, row, valid, cv::CMP_EQ);
        const uchar *known = valid.ptr<uchar>(0);
        float *out = filled.pixels.ptr<float>(y);
        // A run before the first valid pixel touches the edge or the blind band: left alone.
        int x = nextWith(known, begin, width, 255);
        while (x < width) {
            const int holeBegin = nextWith(known, x + 1, width, 0);
            const int holeEnd = nextWith(known, holeBegin, width, 255);
            if (holeEnd >= width)
                break; // none, or it touches the right edge
            const int length = holeEnd - holeBegin;
            if (length <= parameters.maxRun) {
                const float a = out[holeBegin - 1], b = out[holeEnd];
                std::fill_n(out + holeBegin, length, nearer ? std::max(a, b) : std::min(a, b));
                count += length;
            }
            x = holeEnd;
        }
    }
    return count;
}

} // namespace stereoavoid
