#include "core/stereo/MatcherParameters.h"

#include "core/base/EnumNames.h"

#include <algorithm>

namespace stereoavoid {

namespace {

constexpr EnumNameTable<MatcherKind, 3> kMatchers{{
    {MatcherKind::BlockMatching, "bm"},
    {MatcherKind::SemiGlobal, "sgbm"},
    {MatcherKind::Sad, "sad"},
}};

constexpr EnumNameTable<PreFilter, 2> kPreFilters{{
    {PreFilter::NormalizedResponse, "normalized"},
    {PreFilter::XSobel, "xsobel"},
}};

constexpr EnumNameTable<SemiGlobalMode, 4> kModes{{
    {SemiGlobalMode::Sgbm, "sgbm"},
    {SemiGlobalMode::FullDp, "hh"},
    {SemiGlobalMode::Sgbm3Way, "sgbm3way"},
    {SemiGlobalMode::Hh4, "hh4"},
}};

} // namespace

std::string_view toString(MatcherKind kind) { return nameOfEnum(kMatchers, kind); }
std::optional<MatcherKind> matcherKindFromString(std::string_view text) { return enumFromName(kMatchers, text); }
std::string_view toString(PreFilter filter) { return nameOfEnum(kPreFilters, filter); }
std::optional<PreFilter> preFilterFromString(std::string_view text) { return enumFromName(kPreFilters, text); }
std::string_view toString(SemiGlobalMode mode) { return nameOfEnum(kModes, mode); }
std::optional<SemiGlobalMode> semiGlobalModeFromString(std::string_view text) { return enumFromName(kModes, text); }

int SearchRange::blindColumns(int width) const
{
    return std::clamp(minDisparity + numDisparities, 0, std::max(width, 0));
}

MatcherParameters MatcherParameters::defaultsFor(MatcherKind kind)
{
    MatcherParameters p;
    p.kind = kind;
    if (kind == MatcherKind::SemiGlobal) {
        p.blockSize = 3;
        p.preFilterCap = 63;
        p.uniquenessRatio = 10;
        p.speckleRange = 32; // the sample's too: blobs of one surface span more for sgbm
    }
    return p;
}

std::expected<void, std::string> MatcherParameters::validate() const
{
    if ((kind == MatcherKind::BlockMatching || kind == MatcherKind::Sad) && blockSize < 5)
        return std::unexpected("--block-size: " + std::to_string(blockSize)
                               + " is too small for block matching; allowed: an odd number from 5 to 255");
    if (kind == MatcherKind::SemiGlobal && p1 > 0 && p2 > 0 && p2 <= p1)
        return std::unexpected("--p2: " + std::to_string(p2) + " must be greater than --p1 ("
                               + std::to_string(p1) + ")");
    return {};
}

} // namespace stereoavoid
