#pragma once

#include "core/disparity/DisparityMap.h"
#include "core/stereo/MatcherParameters.h"
#include "core/stereo/SpeckleFilter.h"

#include <opencv2/core.hpp>

#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

// SAD block matching with the meaning of OpenCV's StereoBM (pre-filter, texture threshold,
// uniqueness ratio, parabola sub-pixel fit in 1/16 px, speckle filter, left-right check), but
// without StereoBM's blind band: at column x it searches every d in
// [minDisparity, min(maxDisparity, x - blockSize / 2)], so a far point near the left edge gets a
// disparity and only what the right camera cannot see stays invalid (SPEC section 2).
//
// Costs come from running sums: per row, column sums of absolute differences are updated by
// adding the entering row and subtracting the leaving one, and the block sum at x is the one at
// x - 1 plus the entering column minus the leaving one. Rows are split into bands matched in
// parallel; every buffer is kept between frames.
class SadBlockMatcher
{
public:
    explicit SadBlockMatcher(const MatcherParameters &parameters = MatcherParameters::defaultsFor(MatcherKind::Sad));
    ~SadBlockMatcher();
    SadBlockMatcher(const SadBlockMatcher &);
    SadBlockMatcher &operator=(const SadBlockMatcher &);

    // Validates and applies; on error the previous parameters stay. The kind is not looked at:
    // the block matching rules always apply.
    std::expected<void, std::string> setParameters(const MatcherParameters &parameters);
    const MatcherParameters &parameters() const { return m_parameters; }

    // The universal-intrinsics kernel (default) or the plain scalar one; all give the same
    // output. The vector kernel is the widest the CPU has, up to the limit: 64 bytes (AVX-512),
    // 32 (AVX2), else the build's baseline (16, SSE2 on x86-64). Costs that cannot fit 16 bits
    // (2 x pre-filter cap x block size^2 >= 32767) always take the scalar kernel (32-bit sums).
    void setUseSimd(bool useSimd) { m_useSimd = useSimd; }
    bool usesSimd() const { return m_useSimd; }
    void setMaxVectorBytes(int bytes) { m_maxVectorBytes = bytes; }
    int maxVectorBytes() const { return m_maxVectorBytes; }
    // Bytes per vector of the last compute's kernel: 64, 32, 16, or 0 for the scalar one.
    int lastRunVectorBytes() const { return m_lastRunVectorBytes; }
    // Block costs the last compute evaluated: (pixel, disparity) pairs searched.
    long long lastRunEvaluations() const { return m_lastRunEvaluations; }
    // The widest vector this CPU and build allow (what compute takes with no limit set).
    static int widestVectorBytes();
    // Row bands matched in parallel (0: one per OpenCV thread).
    void setBandCount(int bands) { m_bandCount = bands; }

    // Left is the reference. 8-bit grey or BGR(A) images of one size. Disparity in pixels (fixed
    // point / 16), NaN where nothing matched.
    std::expected<DisparityMap, std::string> compute(const cv::Mat &left, const cv::Mat &right);

    // The raw fixed-point output of the last compute (CV_16S, 1/16 px; (minDisparity - 1) x 16
    // where nothing matched), as StereoMatcher::fixedPointDisparity().
    const cv::Mat &fixedPointDisparity() const { return m_fixedPoint; }

    // The leftmost columns where no disparity at all can be searched: the block must lie inside
    // both images, so x - d >= blockSize / 2 for some d >= minDisparity.
    static int blindColumns(const MatcherParameters &parameters, int width);

    // Buffers of one row band, kept between frames (defined with the kernels).
    struct BandScratch;

private:
    void prefilter(const cv::Mat &grey, cv::Mat &out, int padLeft, int padRight, std::vector<int> &buffer);

    MatcherParameters m_parameters;
    bool m_useSimd = true;
    int m_maxVectorBytes = 64;
    int m_lastRunVectorBytes = 0;
    long long m_lastRunEvaluations = 0;
    int m_bandCount = 0;
    cv::Mat m_greyLeft, m_greyRight;
    cv::Mat m_preLeft, m_preRight; // pre-filtered; the right one padded so every block load is in bounds
    std::vector<int> m_normalizeBuffer, m_normalizeBufferRight;
    std::vector<BandScratch> m_bands;
    std::vector<int> m_firstIndex, m_lastIndex, m_chunkBegin, m_chunkEnd, m_columnBegin, m_columnEnd;
    cv::Mat m_fixedPoint;
    SpeckleFilter m_speckleFilter;
};

} // namespace stereoavoid
