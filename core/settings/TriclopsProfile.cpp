#include "core/settings/TriclopsProfile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stereoavoid {

namespace {

int roundUpTo16(long long n)
{
    return static_cast<int>(std::clamp<long long>((n + 15) / 16 * 16, 16, std::numeric_limits<int>::max() / 16 * 16));
}

int oddWithin(int n, int low, int high)
{
    if (n % 2 == 0)
        ++n;
    return std::clamp(n, low, high);
}

} // namespace

Settings triclopsProfile(const TriclopsCalibration &calibration, const Settings &base, int frameWidth)
{
    Settings s = base;
    const TriclopsStereoSettings &t = calibration.stereo;
    const double scale = frameWidth > 0 && t.resolution.width > 0 ? double(frameWidth) / t.resolution.width : 1.0;
    // The reader bounds the stored values by the processing width, so that scaled they stay
    // within the frame's; the clamp only keeps a width given here from overflowing.
    const auto scaled = [scale](int v) {
        return static_cast<int>(std::clamp<long long>(std::llround(v * scale), std::numeric_limits<int>::min() / 2,
                                                      std::numeric_limits<int>::max() / 2));
    };

    MatcherParameters &m = s.matcher;
    if (m.kind == MatcherKind::SemiGlobal) {
        // Triclops correlates with the sum of absolute differences over a window: block matching,
        // ours unless OpenCV's was chosen (ours has no blind band).
        const SearchRange keepRange = m.range;
        m = MatcherParameters::defaultsFor(MatcherKind::Sad);
        m.range = keepRange;
    }
    m.range.minDisparity = scaled(t.minDisparity);
    // Triclops searches min..max inclusive: our range must reach max, so min + num - 1 >= max.
    m.range.numDisparities = roundUpTo16(static_cast<long long>(scaled(t.maxDisparity)) - m.range.minDisparity + 1);
    m.blockSize = oddWithin(scaled(t.stereoMaskSize), 5, 255);
    m.preFilterType = t.edgeCorrelation ? PreFilter::XSobel : PreFilter::NormalizedResponse;
    if (t.edgeMaskSize > 0)
        m.preFilterSize = oddWithin(scaled(t.edgeMaskSize), 5, 255);
    return s;
}

} // namespace stereoavoid
