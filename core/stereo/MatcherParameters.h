#pragma once

#include <expected>
#include <optional>
#include <string>
#include <string_view>

namespace stereoavoid {

// The disparity search range of the matcher; also bounds a map read from a file.
struct SearchRange {
    int minDisparity = 0;
    int numDisparities = 256;

    int maxDisparity() const { return minDisparity + numDisparities - 1; }
    // OpenCV's matchers search nothing in the leftmost min + num columns (SPEC section 2).
    int blindColumns(int width) const;
    bool operator==(const SearchRange &) const = default;
};

// Sad: our own SAD block matcher (SadBlockMatcher), StereoBM's rules without its blind band.
enum class MatcherKind { BlockMatching, SemiGlobal, Sad };
enum class PreFilter { NormalizedResponse, XSobel };
enum class SemiGlobalMode { Sgbm, FullDp, Sgbm3Way, Hh4 };

// Every parameter of the stereo matchers (OpenCV StereoBM and StereoSGBM). The member defaults
// are block matching's: the search range reaches 255 px for a Bumblebee2 at 640x480 and the
// paper's T = 120 px; a 15 px block (OpenCV's stereo_match sample uses 9) scores better on
// Middlebury and KITTI and fills more of the Bumblebee2's low-texture scenes.
struct MatcherParameters {
    MatcherKind kind = MatcherKind::Sad; // no blind band: a window is never unseen by accident
    SearchRange range;
    int blockSize = 15;
    PreFilter preFilterType = PreFilter::XSobel;
    int preFilterSize = 9;
    int preFilterCap = 31;
    int textureThreshold = 10;
    int uniquenessRatio = 15;
    int speckleWindowSize = 100;
    int speckleRange = 2; // pixels, for every matcher (OpenCV: "1 or 2 is good enough")
    int disp12MaxDiff = 1;
    int p1 = 0; // SGBM smoothness penalties; 0: 8 and 32 x channels x blockSize^2
    int p2 = 0;
    SemiGlobalMode mode = SemiGlobalMode::Sgbm;

    bool operator==(const MatcherParameters &) const = default;

    // Each matcher's own defaults; semi-global matching takes OpenCV's stereo_match sample
    // settings (block 3, pre-filter cap 63, uniqueness 10), which score best for it.
    static MatcherParameters defaultsFor(MatcherKind kind);

    int effectiveP1(int channels) const { return p1 > 0 ? p1 : 8 * channels * blockSize * blockSize; }
    int effectiveP2(int channels) const { return p2 > 0 ? p2 : 32 * channels * blockSize * blockSize; }

    // Checks that OpenCV will accept these values for this matcher; the message names the
    // option and what is allowed.
    std::expected<void, std::string> validate() const;
};

std::string_view toString(MatcherKind kind);
std::optional<MatcherKind> matcherKindFromString(std::string_view text);
std::string_view toString(PreFilter filter);
std::optional<PreFilter> preFilterFromString(std::string_view text);
std::string_view toString(SemiGlobalMode mode);
std::optional<SemiGlobalMode> semiGlobalModeFromString(std::string_view text);

} // namespace stereoavoid
