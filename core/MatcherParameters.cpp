#include "core/MatcherParameters.h"

#include <algorithm>

namespace stereoavoid {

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
