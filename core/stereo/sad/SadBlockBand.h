#pragma once

// Internal to SadBlockMatcher: one band of rows to match, and the kernels that match it. The
// vector kernel is compiled once per instruction set (SadBlockMatcher.cpp: the build's baseline,
// SSE2 on x86-64; SadBlockMatcherAvx2.cpp: AVX2; SadBlockMatcherAvx512.cpp: AVX-512), so this
// header holds plain data only.
#include "core/stereo/sad/SadBlockMatcher.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stereoavoid {

struct SadBlockMatcher::BandScratch {
    std::vector<std::int16_t> columnSums16, costs16, rightBest16;
    std::vector<std::int32_t> columnSums32, costs32, rightBest32;
    std::vector<int> textureColumns, texture, bestIndex, candidateMin, rowMin, parabolaNumerator, parabolaDenominator;
};

// Disparities are handled in chunks of one vector of bytes (16, 32 or 64), by index
// k = maxDisparity - d, so that the right-image pixels of consecutive k are consecutive bytes, as
// in StereoBM. Per column: the searched range [first, last], the chunks [chunkBegin, chunkEnd)
// holding it, and the chunks [columnBegin, columnEnd) of its column sums that some block uses.
struct SadBlockGeometry {
    int width = 0, height = 0, half = 0, minDisparity = 0, maxDisparity = 0;
    int chunk = 16, lanes = 0, padLeft = 0;
    int xFirst = 0, xLast = -1;
    const int *first = nullptr, *last = nullptr, *chunkBegin = nullptr, *chunkEnd = nullptr;
    const int *columnBegin = nullptr, *columnEnd = nullptr;
};

// Output rows [y0, y1) of one band, all inside [half, height - half).
struct SadBlockBand {
    const SadBlockGeometry *geometry = nullptr;
    int textureThreshold = 0, uniquenessRatio = 0, disp12MaxDiff = -1, preFilterCap = 31;
    const cv::Mat *left = nullptr;  // pre-filtered
    const cv::Mat *right = nullptr; // pre-filtered, padded by geometry->padLeft columns on the left
    int y0 = 0, y1 = 0;
    SadBlockMatcher::BandScratch *scratch = nullptr;
    cv::Mat *output = nullptr; // CV_16S, filled with the unmatched value beforehand
};

void matchSadBandScalar(const SadBlockBand &band);
void matchSadBandBaseline(const SadBlockBand &band); // needs geometry->chunk == sadBaselineChunk()
int sadBaselineChunk();                              // 0 when the build has no vector unit
void matchSadBandAvx2(const SadBlockBand &band);     // needs geometry->chunk == 32
bool sadAvx2Built();
void matchSadBandAvx512(const SadBlockBand &band);   // needs geometry->chunk == 64
bool sadAvx512Built();

} // namespace stereoavoid
