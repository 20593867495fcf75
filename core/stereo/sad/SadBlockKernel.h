#pragma once

// Internal to SadBlockMatcher: the matching kernels as templates, compiled by each file that
// includes this one with the universal intrinsics of its own instruction set (the including file
// sets that up first). Everything here has internal linkage, so the copies never mix.
#include "core/stereo/sad/SadBlockBand.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cstdlib>

namespace stereoavoid {
namespace {

constexpr std::array<short, 64> kLaneIndex = [] {
    std::array<short, 64> a{};
    for (std::size_t i = 0; i < a.size(); ++i)
        a[i] = static_cast<short>(i);
    return a;
}();

// One step along a row at column c: the column sums of c move down one row (when Update), and
// when the block centred at x = c - half is searched, its costs are computed from them: from the
// previous column's costs (chunks >= initEnd) or summed afresh (chunks that were not searched one
// column to the left). The smallest cost over [first, last] is returned and, for the left-right
// check, folded into the right image's best costs.
template <class Cost>
struct Step {
    Cost *sums = nullptr; // column sums, `lanes` per column
    int lanes = 0, c = 0, half = 0;
    const uchar *rightIn = nullptr, *rightOut = nullptr; // right rows entering and leaving, at index 0 of column c
    uchar leftIn = 0, leftOut = 0;
    int columnBegin = 0, columnEnd = 0;
    Cost *costs = nullptr;
    const Cost *previous = nullptr;
    int blockBegin = 0, blockEnd = 0, initEnd = 0, first = 0, last = 0;
    Cost *rightBest = nullptr;
};

// Universal intrinsics (the width of the including file) on 16-bit costs. Sums wrap (paddw), which is exact because every
// true block cost fits below kMax (checked before this kernel is chosen).
struct VectorKernel {
    using Cost = std::int16_t;
    static constexpr int kMax = SHRT_MAX;

    static std::vector<Cost> &columnSums(SadBlockMatcher::BandScratch &s) { return s.columnSums16; }
    static std::vector<Cost> &costs(SadBlockMatcher::BandScratch &s) { return s.costs16; }
    static std::vector<Cost> &rightBest(SadBlockMatcher::BandScratch &s) { return s.rightBest16; }

#if CV_SIMD
    static constexpr int kChunk = cv::v_uint8::nlanes, kHalf = cv::v_int16::nlanes;

    static void addColumn(Cost *sums, const uchar *right, uchar left, int j0, int j1)
    {
        const cv::v_uint8 l = cv::vx_setall_u8(left);
        for (int j = j0; j < j1; j += kChunk) {
            cv::v_uint16 a0, a1;
            cv::v_expand(cv::v_absdiff(l, cv::vx_load(right + j)), a0, a1);
            cv::v_store(sums + j, cv::v_add_wrap(cv::vx_load(sums + j), cv::v_reinterpret_as_s16(a0)));
            cv::v_store(sums + j + kHalf, cv::v_add_wrap(cv::vx_load(sums + j + kHalf), cv::v_reinterpret_as_s16(a1)));
        }
    }

    template <bool Update, bool LeftRight>
    [[gnu::always_inline]] static int advance(const Step<Cost> &s)
    {
        Cost *column = s.sums + s.c * s.lanes;
        const cv::v_uint8 li = cv::vx_setall_u8(s.leftIn), lo = cv::vx_setall_u8(s.leftOut);
        // The row entering the block adds its differences, the row leaving takes its own away
        // (recomputed: cheaper than keeping a ring of rows in memory).
        const auto moveDown = [&](int j, cv::v_int16 &n0, cv::v_int16 &n1) {
            if constexpr (Update) {
                cv::v_uint16 i0, i1, o0, o1;
                cv::v_expand(cv::v_absdiff(li, cv::vx_load(s.rightIn + j)), i0, i1);
                cv::v_expand(cv::v_absdiff(lo, cv::vx_load(s.rightOut + j)), o0, o1);
                n0 = cv::v_add_wrap(cv::vx_load(column + j), cv::v_reinterpret_as_s16(cv::v_sub_wrap(i0, o0)));
                n1 = cv::v_add_wrap(cv::vx_load(column + j + kHalf), cv::v_reinterpret_as_s16(cv::v_sub_wrap(i1, o1)));
                cv::v_store(column + j, n0);
                cv::v_store(column + j + kHalf, n1);
            } else {
                n0 = cv::vx_load(column + j);
                n1 = cv::vx_load(column + j + kHalf);
            }
        };
        cv::v_int16 n0, n1;
        if constexpr (Update) {
            for (int j = s.columnBegin; j < s.blockBegin; j += kChunk)
                moveDown(j, n0, n1);
        }
        const cv::v_int16 maxv = cv::vx_setall_s16(SHRT_MAX);
        cv::v_int16 best = maxv;
        if (s.blockBegin < s.blockEnd) {
            // The column leaving the block; none for a column whose chunks are all summed afresh.
            const Cost *out = s.initEnd < s.blockEnd ? s.sums + (s.c - 2 * s.half - 1) * s.lanes : column;
            const cv::v_int16 seq = cv::vx_load(kLaneIndex.data()), halfStep = cv::vx_setall_s16(kHalf);
            const cv::v_int16 lowest = cv::vx_setall_s16(static_cast<short>(s.first));
            const cv::v_int16 highest = cv::vx_setall_s16(static_cast<short>(s.last));
            for (int j = s.blockBegin; j < s.blockEnd; j += kChunk) {
                moveDown(j, n0, n1);
                cv::v_int16 a, b;
                if (j < s.initEnd) {
                    a = b = cv::vx_setzero_s16();
                    for (const Cost *col = column - 2 * s.half * s.lanes; col <= column; col += s.lanes) {
                        a = cv::v_add_wrap(a, cv::vx_load(col + j));
                        b = cv::v_add_wrap(b, cv::vx_load(col + j + kHalf));
                    }
                } else {
                    a = cv::v_add_wrap(cv::vx_load(s.previous + j), cv::v_sub_wrap(n0, cv::vx_load(out + j)));
                    b = cv::v_add_wrap(cv::vx_load(s.previous + j + kHalf), cv::v_sub_wrap(n1, cv::vx_load(out + j + kHalf)));
                }
                cv::v_store(s.costs + j, a);
                cv::v_store(s.costs + j + kHalf, b);
                if (j < s.first || j + kChunk - 1 > s.last) {
                    // A partial chunk: lanes outside the searched range take no part.
                    const cv::v_int16 k0 = seq + cv::vx_setall_s16(static_cast<short>(j)), k1 = k0 + halfStep;
                    a = cv::v_select((k0 >= lowest) & (k0 <= highest), a, maxv);
                    b = cv::v_select((k1 >= lowest) & (k1 <= highest), b, maxv);
                }
                best = cv::v_min(best, cv::v_min(a, b));
                if constexpr (LeftRight) {
                    cv::v_store(s.rightBest + j, cv::v_min(cv::vx_load(s.rightBest + j), a));
                    cv::v_store(s.rightBest + j + kHalf, cv::v_min(cv::vx_load(s.rightBest + j + kHalf), b));
                }
            }
        }
        if constexpr (Update) {
            for (int j = std::max(s.blockEnd, s.columnBegin); j < s.columnEnd; j += kChunk)
                moveDown(j, n0, n1);
        }
        return cv::v_reduce_min(best);
    }

    // The first and last index in [first, last] whose cost is <= threshold. Stops as soon as the
    // answer is known: at the first hit when only that is wanted, or when the hits span more
    // than 3 indices (not unique).
    static void belowThreshold(const Cost *costs, int j0, int j1, int first, int last, int threshold, bool span,
                               int &hitFirst, int &hitLast)
    {
        hitFirst = hitLast = -1;
        const cv::v_int16 above = cv::vx_setall_s16(static_cast<short>(std::min(threshold, kMax - 1) + 1));
        for (int j = j0; j < j1; j += kChunk) {
            const cv::v_int16 a = above > cv::vx_load(costs + j), b = above > cv::vx_load(costs + j + kHalf);
            if (!cv::v_check_any(a | b))
                continue;
            unsigned bits = static_cast<unsigned>(cv::v_signmask(cv::v_pack(a, b)));
            if (j < first)
                bits &= ~((1u << (first - j)) - 1u);
            if (j + kChunk - 1 > last)
                bits &= (1u << (last - j + 1)) - 1u;
            if (bits == 0)
                continue;
            if (hitFirst < 0) {
                hitFirst = j + std::countr_zero(bits);
                if (!span)
                    return;
            }
            hitLast = j + std::bit_width(bits) - 1;
            if (hitLast - hitFirst > 2)
                return;
        }
    }
#endif
};

// The same computation in plain C++ on 32-bit sums: the reference for the vector kernel, and the
// kernel for costs too large for 16 bits.
struct ScalarKernel {
    using Cost = std::int32_t;
    static constexpr int kMax = INT_MAX;

    static std::vector<Cost> &columnSums(SadBlockMatcher::BandScratch &s) { return s.columnSums32; }
    static std::vector<Cost> &costs(SadBlockMatcher::BandScratch &s) { return s.costs32; }
    static std::vector<Cost> &rightBest(SadBlockMatcher::BandScratch &s) { return s.rightBest32; }

    static void addColumn(Cost *sums, const uchar *right, uchar left, int j0, int j1)
    {
        for (int k = j0; k < j1; ++k)
            sums[k] += std::abs(int(left) - int(right[k]));
    }

    template <bool Update, bool LeftRight>
    [[gnu::always_inline]] static int advance(const Step<Cost> &s)
    {
        Cost *column = s.sums + s.c * s.lanes;
        if constexpr (Update) {
            for (int k = s.columnBegin; k < s.columnEnd; ++k)
                column[k] += std::abs(int(s.leftIn) - int(s.rightIn[k])) - std::abs(int(s.leftOut) - int(s.rightOut[k]));
        }
        const Cost *out = s.initEnd < s.blockEnd ? s.sums + (s.c - 2 * s.half - 1) * s.lanes : column;
        int best = kMax;
        for (int k = s.blockBegin; k < s.blockEnd; ++k) {
            Cost cost = 0;
            if (k < s.initEnd) {
                for (const Cost *col = column - 2 * s.half * s.lanes; col <= column; col += s.lanes)
                    cost += col[k];
            } else {
                cost = s.previous[k] + column[k] - out[k];
            }
            s.costs[k] = cost;
            if (k < s.first || k > s.last)
                continue;
            best = std::min(best, cost);
            if constexpr (LeftRight)
                s.rightBest[k] = std::min(s.rightBest[k], cost);
        }
        return best;
    }

    static void belowThreshold(const Cost *costs, int, int, int first, int last, int threshold, bool span,
                               int &hitFirst, int &hitLast)
    {
        hitFirst = hitLast = -1;
        for (int k = first; k <= last; ++k) {
            if (costs[k] > threshold)
                continue;
            if (hitFirst < 0) {
                hitFirst = k;
                if (!span)
                    return;
            }
            hitLast = k;
            if (hitLast - hitFirst > 2)
                return;
        }
    }
};

// One band of output rows, matched with Kernel.
template <class Kernel>
void matchBand(const SadBlockBand &band)
{
    const SadBlockGeometry &g = *band.geometry;
    const cv::Mat &left = *band.left, &right = *band.right;
    cv::Mat &output = *band.output;
    SadBlockMatcher::BandScratch &s = *band.scratch;
    const int preFilterCap = band.preFilterCap, y0 = band.y0, y1 = band.y1;
    using Cost = typename Kernel::Cost;
    const int width = g.width, lanes = g.lanes, half = g.half, dmax = g.maxDisparity;
    const bool leftRight = band.disp12MaxDiff >= 0;

    std::vector<Cost> &sumsVec = Kernel::columnSums(s);
    std::vector<Cost> &costsVec = Kernel::costs(s);
    std::vector<Cost> &rightVec = Kernel::rightBest(s);
    sumsVec.resize(std::size_t(width) * std::size_t(lanes));
    costsVec.resize(std::size_t(leftRight ? width : 2) * std::size_t(lanes));
    rightVec.resize(std::size_t(width + lanes));
    s.textureColumns.assign(std::size_t(width), 0);
    s.texture.resize(std::size_t(width));
    s.bestIndex.resize(std::size_t(width));
    s.rowDisparity.resize(std::size_t(width));
    Cost *sums = sumsVec.data();
    Cost *rightBest = rightVec.data();
    int *textureColumns = s.textureColumns.data(), *texture = s.texture.data(), *bestIndex = s.bestIndex.data();
    short *rowDisparity = s.rowDisparity.data();
    const auto costRow = [&](int x) { return costsVec.data() + std::size_t(leftRight ? x : (x & 1)) * std::size_t(lanes); };
    // Right-image pixel of column c at index 0 (disparity dmax), in the padded right image.
    const int rightOffset = g.padLeft - dmax;

    // Column sums and texture of the band's first row, summed over its block rows.
    for (int c = 0; c < width; ++c)
        std::fill(sums + c * lanes + g.columnBegin[c], sums + c * lanes + g.columnEnd[c], Cost(0));
    for (int y = y0 - half; y <= y0 + half; ++y) {
        const uchar *l = left.ptr<uchar>(y), *r = right.ptr<uchar>(y) + rightOffset;
        for (int c = 0; c < width; ++c) {
            if (g.columnBegin[c] < g.columnEnd[c])
                Kernel::addColumn(sums + c * lanes, r + c, l[c], g.columnBegin[c], g.columnEnd[c]);
            textureColumns[c] += std::abs(int(l[c]) - preFilterCap);
        }
    }

    for (int y = y0; y < y1; ++y) {
        const uchar *leftIn = left.ptr<uchar>(std::min(y + half, g.height - 1));
        const uchar *leftOut = left.ptr<uchar>(std::max(y - half - 1, 0));
        const uchar *rightIn = right.ptr<uchar>(std::min(y + half, g.height - 1)) + rightOffset;
        const uchar *rightOut = right.ptr<uchar>(std::max(y - half - 1, 0)) + rightOffset;
        const bool update = y > y0;

        if (update) {
            for (int c = 0; c < width; ++c)
                textureColumns[c] += std::abs(int(leftIn[c]) - preFilterCap) - std::abs(int(leftOut[c]) - preFilterCap);
        }
        if (g.xFirst <= g.xLast) {
            int t = 0;
            for (int c = g.xFirst - half; c <= g.xFirst + half; ++c)
                t += textureColumns[c];
            texture[g.xFirst] = t;
            for (int x = g.xFirst + 1; x <= g.xLast; ++x) {
                t += textureColumns[x + half] - textureColumns[x - half - 1];
                texture[x] = t;
            }
        }
        if (leftRight)
            std::fill(rightVec.begin(), rightVec.end(), Cost(Kernel::kMax));

        // Instantiated per (update, left-right) so that the kernel step inlines into the sweep.
        const auto sweep = [&]<bool Update, bool LeftRight>() {
            for (int c = 0; c < width; ++c) {
                const int x = c - half; // the block centred here now has all its column sums
                const bool searched = x >= g.xFirst && x <= g.xLast;
                if (!searched && (!Update || g.columnBegin[c] >= g.columnEnd[c]))
                    continue;
                Step<Cost> step;
                step.sums = sums;
                step.lanes = lanes;
                step.c = c;
                step.half = half;
                step.rightIn = rightIn + c;
                step.rightOut = rightOut + c;
                step.leftIn = leftIn[c];
                step.leftOut = leftOut[c];
                step.columnBegin = g.columnBegin[c];
                step.columnEnd = g.columnEnd[c];
                if (!searched) {
                    step.blockBegin = step.blockEnd = step.columnBegin;
                    Kernel::template advance<Update, LeftRight>(step);
                    continue;
                }
                Cost *costs = costRow(x);
                const int first = g.first[x], last = g.last[x];
                step.costs = costs;
                step.previous = x > g.xFirst ? costRow(x - 1) : costs;
                step.blockBegin = g.chunkBegin[x];
                step.blockEnd = g.chunkEnd[x];
                step.initEnd = x > g.xFirst ? g.chunkBegin[x - 1] : g.chunkEnd[x];
                step.first = first;
                step.last = last;
                step.rightBest = rightBest + x;
                const int minCost = Kernel::template advance<Update, LeftRight>(step);
                bestIndex[x] = -1;
                if (texture[x] < band.textureThreshold)
                    continue;

                // Uniqueness as StereoBM: every cost more than one index away from the best must
                // exceed best + best * ratio / 100; the hits at or below that span at most 3.
                const bool unique = band.uniquenessRatio > 0;
                const int threshold = unique ? minCost + minCost * band.uniquenessRatio / 100 : minCost;
                int hitFirst = -1, hitLast = -1;
                Kernel::belowThreshold(costs, g.chunkBegin[x], g.chunkEnd[x], first, last, threshold, unique, hitFirst,
                                       hitLast);
                if (hitFirst < 0)
                    continue; // cannot happen: the best itself is a hit
                int b = hitFirst;
                if (unique) {
                    if (hitLast - hitFirst > 2)
                        continue;
                    while (costs[b] != minCost) // ties go to the larger disparity (smaller index), as StereoBM
                        ++b;
                    if (hitFirst < b - 1 || hitLast > b + 1)
                        continue;
                }

                // Parabola through the neighbours, StereoBM's fixed-point formula.
                const int d = dmax - b;
                int offset = 0;
                if (b > first && b < last) {
                    const int p = costs[b + 1], n = costs[b - 1];
                    const int denominator = p + n - 2 * int(costs[b]) + std::abs(p - n);
                    offset = denominator != 0 ? (p - n) * 256 / denominator : 0;
                }
                bestIndex[x] = b;
                rowDisparity[x] = static_cast<short>((d * 256 + offset + 15) >> 4);
            }
        };
        if (update)
            leftRight ? sweep.template operator()<true, true>() : sweep.template operator()<true, false>();
        else
            leftRight ? sweep.template operator()<false, true>() : sweep.template operator()<false, false>();

        short *out = output.ptr<short>(y);
        for (int x = g.xFirst; x <= g.xLast; ++x) {
            const int b = bestIndex[x];
            if (b < 0)
                continue;
            if (leftRight) {
                // The right pixel this one lands on must have its own best match (over the same
                // costs) within disp12MaxDiff of ours.
                const int d = dmax - b, target = rightBest[x + b];
                bool consistent = false;
                for (int d2 = std::max(g.minDisparity, d - band.disp12MaxDiff);
                     d2 <= std::min(dmax, d + band.disp12MaxDiff) && !consistent; ++d2) {
                    const int x2 = x - d + d2, k2 = dmax - d2;
                    if (x2 < g.xFirst || x2 > g.xLast || k2 < g.first[x2] || k2 > g.last[x2])
                        continue;
                    consistent = costRow(x2)[k2] == target;
                }
                if (!consistent)
                    continue;
            }
            out[x] = rowDisparity[x];
        }
    }
}

} // namespace
} // namespace stereoavoid
