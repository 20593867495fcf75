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
#include <cstdint>
#include <cstdlib>
#include <type_traits>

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

    static constexpr bool kSteady = true;

    // Chunk j of a column's sums moves down a row: the row entering the block adds its
    // differences, the row leaving takes its own away (recomputed: cheaper than keeping a ring of
    // rows in memory). n0, n1: the new sums.
    template <bool Update>
    [[gnu::always_inline]] static void columnStep(Cost *column, const uchar *rightIn, const uchar *rightOut,
                                                  const cv::v_uint8 &li, const cv::v_uint8 &lo, int j, cv::v_int16 &n0,
                                                  cv::v_int16 &n1)
    {
        if constexpr (Update) {
            // Pre-filtered pixels are at most 126, so the change fits a signed byte: one widening
            // instead of two.
            const cv::v_uint8 entering = cv::v_absdiff(li, cv::vx_load(rightIn + j));
            const cv::v_uint8 leaving = cv::v_absdiff(lo, cv::vx_load(rightOut + j));
            cv::v_int16 d0, d1;
            cv::v_expand(cv::v_reinterpret_as_s8(cv::v_sub_wrap(entering, leaving)), d0, d1);
            n0 = cv::v_add_wrap(cv::vx_load(column + j), d0);
            n1 = cv::v_add_wrap(cv::vx_load(column + j + kHalf), d1);
            cv::v_store(column + j, n0);
            cv::v_store(column + j + kHalf, n1);
        } else {
            n0 = cv::vx_load(column + j);
            n1 = cv::vx_load(column + j + kHalf);
        }
    }

    // The pixels [xBegin, xEnd] of the middle of a row, where each one and its column search the
    // whole range in N full chunks: advance's steps, with each pixel's costs kept in registers for
    // the next one's instead of read back from memory. done(x, smallest cost) after each pixel;
    // costRow(x) as in matchBand, costRow(xBegin - 1) holding the costs to start from.
    template <int N, bool Update, bool LeftRight, class CostRow, class Done>
    [[gnu::always_inline]] static void advanceSteady(Cost *sums, int lanes, int half, const uchar *leftIn,
                                                     const uchar *leftOut, const uchar *rightIn, const uchar *rightOut,
                                                     Cost *rightBest, int xBegin, int xEnd, CostRow costRow, Done done)
    {
        cv::v_int16 a[N], b[N];
        const Cost *start = costRow(xBegin - 1);
        #pragma GCC unroll 16
        for (int k = 0; k < N; ++k) {
            a[k] = cv::vx_load(start + k * kChunk);
            b[k] = cv::vx_load(start + k * kChunk + kHalf);
        }
        for (int x = xBegin; x <= xEnd; ++x) {
            const int c = x + half;
            Cost *column = sums + c * lanes;
            const Cost *out = sums + (c - 2 * half - 1) * lanes;
            const cv::v_uint8 li = cv::vx_setall_u8(leftIn[c]), lo = cv::vx_setall_u8(leftOut[c]);
            Cost *costs = costRow(x);
            cv::v_int16 best = cv::vx_setall_s16(SHRT_MAX);
            #pragma GCC unroll 16
            for (int k = 0; k < N; ++k) {
                const int j = k * kChunk;
                cv::v_int16 n0, n1;
                columnStep<Update>(column, rightIn + c, rightOut + c, li, lo, j, n0, n1);
                a[k] = cv::v_add_wrap(a[k], cv::v_sub_wrap(n0, cv::vx_load(out + j)));
                b[k] = cv::v_add_wrap(b[k], cv::v_sub_wrap(n1, cv::vx_load(out + j + kHalf)));
                cv::v_store(costs + j, a[k]);
                cv::v_store(costs + j + kHalf, b[k]);
                best = cv::v_min(best, cv::v_min(a[k], b[k]));
                if constexpr (LeftRight) {
                    Cost *r = rightBest + x + j;
                    cv::v_store(r, cv::v_min(cv::vx_load(r), a[k]));
                    cv::v_store(r + kHalf, cv::v_min(cv::vx_load(r + kHalf), b[k]));
                }
            }
            done(x, minOfLanes(best));
        }
    }

    template <bool Update, bool LeftRight>
    [[gnu::always_inline]] static int advance(const Step<Cost> &s)
    {
        Cost *column = s.sums + s.c * s.lanes;
        const cv::v_uint8 li = cv::vx_setall_u8(s.leftIn), lo = cv::vx_setall_u8(s.leftOut);
        const auto moveDown = [&](int j, cv::v_int16 &n0, cv::v_int16 &n1) {
            columnStep<Update>(column, s.rightIn, s.rightOut, li, lo, j, n0, n1);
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
        return minOfLanes(best);
    }

    // The smallest lane; costs are never negative, so SSE4.1's unsigned minimum-with-position
    // instruction (one step for eight lanes) gives it where the build has it.
    [[gnu::always_inline]] static int minOfLanes(const cv::v_int16 &v)
    {
#if CV_AVX512_SKX
        const __m256i h = _mm256_min_epu16(_mm512_castsi512_si256(v.val), _mm512_extracti64x4_epi64(v.val, 1));
        return _mm_cvtsi128_si32(_mm_minpos_epu16(_mm_min_epu16(_mm256_castsi256_si128(h), _mm256_extracti128_si256(h, 1)))) & 0xffff;
#elif CV_AVX2
        const __m128i q = _mm_min_epu16(_mm256_castsi256_si128(v.val), _mm256_extracti128_si256(v.val, 1));
        return _mm_cvtsi128_si32(_mm_minpos_epu16(q)) & 0xffff;
#else
        return cv::v_reduce_min(v);
#endif
    }

    // Bit i set when costs[j + i] <= threshold, for the kChunk lanes of the chunk at j.
    [[gnu::always_inline]] static std::uint64_t lanesAtOrBelow(const Cost *costs, int j, short threshold)
    {
#if CV_AVX512_SKX
        const __m512i t = _mm512_set1_epi16(threshold);
        const std::uint64_t low = _mm512_cmple_epi16_mask(_mm512_loadu_si512(costs + j), t);
        const std::uint64_t high = _mm512_cmple_epi16_mask(_mm512_loadu_si512(costs + j + kHalf), t);
        return low | high << 32;
#else
        const cv::v_int16 t = cv::vx_setall_s16(threshold);
        const cv::v_int16 a = cv::vx_load(costs + j) <= t, b = cv::vx_load(costs + j + kHalf) <= t;
        return static_cast<std::uint64_t>(static_cast<unsigned>(cv::v_signmask(cv::v_pack(a, b))));
#endif
    }

    // The first and last index in [first, last] whose cost is <= threshold (-1 for none); stops
    // once the hits span more than 3 indices (not unique). Most chunks hold no hit at all.
    [[gnu::always_inline]] static void hits(const Cost *costs, int j0, int j1, int first, int last, int threshold,
                                            int &hitFirst, int &hitLast)
    {
        constexpr std::uint64_t chunkBits = kChunk == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << kChunk) - 1u;
        const short t = static_cast<short>(std::min(threshold, kMax));
        hitFirst = hitLast = -1;
        for (int j = j0; j < j1; j += kChunk) {
            std::uint64_t bits = lanesAtOrBelow(costs, j, t);
            if (bits == 0)
                continue;
            bits &= ~std::uint64_t(0) << std::clamp(first - j, 0, kChunk - 1);
            bits &= chunkBits >> std::clamp(j + kChunk - 1 - last, 0, kChunk - 1);
            if (bits == 0)
                continue;
            if (hitFirst < 0)
                hitFirst = j + std::countr_zero(bits);
            hitLast = j + 63 - std::countl_zero(bits);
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
    static constexpr bool kSteady = false; // no advanceSteady: the reference keeps one path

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

    // As the vector kernel's, but stops once the hits span more than 3 indices (not unique).
    static void hits(const Cost *costs, int, int, int first, int last, int threshold, int &hitFirst, int &hitLast)
    {
        hitFirst = hitLast = -1;
        for (int k = first; k <= last; ++k) {
            if (costs[k] > threshold)
                continue;
            if (hitFirst < 0)
                hitFirst = k;
            hitLast = k;
            if (hitLast - hitFirst > 2)
                return;
        }
    }
};

// One band of output rows, matched with Kernel.
//
// The left-right check asks whether the right pixel that pixel x lands on (at its best disparity
// d) has its own best cost, over all left pixels that land on it, at a disparity within
// disp12MaxDiff = m of d: pixel x + e at d + e, |e| <= m. Those candidates are part of what the
// right pixel's best is taken over, so the check is that their smallest cost equals it. Only the
// cost rows of the last 2m + 1 pixels are kept (a ring, in L1 for small m); each pixel's smallest
// candidate is taken as soon as pixel x + m is costed, and compared after the row, when the right
// image's best costs are final.
template <class Kernel>
void matchBand(const SadBlockBand &band)
{
    using Cost = typename Kernel::Cost;
    // Everything the sweep reads, as plain locals: the per-pixel code then keeps them in registers
    // instead of reloading them through references after every store.
    const SadBlockGeometry &g = *band.geometry;
    const cv::Mat &left = *band.left, &right = *band.right;
    cv::Mat &output = *band.output;
    SadBlockMatcher::BandScratch &s = *band.scratch;
    const int preFilterCap = band.preFilterCap, y0 = band.y0, y1 = band.y1;
    const int width = g.width, height = g.height, lanes = g.lanes, half = g.half, dmax = g.maxDisparity;
    const int minDisparity = g.minDisparity, xFirst = g.xFirst, xLast = g.xLast;
    const int textureThreshold = band.textureThreshold, uniquenessRatio = band.uniquenessRatio;
    const int *const firstOf = g.first, *const lastOf = g.last, *const chunkBeginOf = g.chunkBegin,
              *const chunkEndOf = g.chunkEnd, *const columnBeginOf = g.columnBegin, *const columnEndOf = g.columnEnd;
    const bool leftRight = band.disp12MaxDiff >= 0;
    const int reach = leftRight ? std::min(band.disp12MaxDiff, dmax - minDisparity) : 0;
    // A pixel's winner is searched kDecideLag pixels after its costs (see the sweep), so the ring
    // holds the cost rows of that many more pixels.
    constexpr int kDecideLag = 4;
    const int ringMask = int(std::bit_ceil(unsigned(2 * reach + 1 + kDecideLag))) - 1; // a power of two: no division per pixel

    std::vector<Cost> &sumsVec = Kernel::columnSums(s);
    std::vector<Cost> &costsVec = Kernel::costs(s);
    std::vector<Cost> &rightVec = Kernel::rightBest(s);
    sumsVec.resize(std::size_t(width) * std::size_t(lanes));
    costsVec.resize(std::size_t(ringMask + 1) * std::size_t(lanes) + 1); // + 1: see decide
    rightVec.resize(std::size_t(width + lanes));
    s.textureColumns.assign(std::size_t(width), 0);
    s.texture.resize(std::size_t(width));
    s.bestIndex.resize(std::size_t(width));
    s.parabolaNumerator.resize(std::size_t(width));
    s.parabolaDenominator.resize(std::size_t(width));
    s.candidateMin.resize(std::size_t(width));
    s.rowMin.resize(std::size_t(width));
    Cost *const sums = sumsVec.data();
    Cost *const costsBase = costsVec.data();
    Cost *const rightBest = rightVec.data();
    int *const textureColumns = s.textureColumns.data(), *const texture = s.texture.data();
    int *const bestIndex = s.bestIndex.data(), *const candidateMin = s.candidateMin.data(), *const rowMin = s.rowMin.data();
    int *const parabolaNumerator = s.parabolaNumerator.data(), *const parabolaDenominator = s.parabolaDenominator.data();
    const auto costRow = [=](int x) { return costsBase + std::size_t(x & ringMask) * std::size_t(lanes); };
    // Right-image pixel of column c at index 0 (disparity dmax), in the padded right image.
    const int rightOffset = g.padLeft - dmax;
    // The middle of the row for advanceSteady: pixels (and the columns that complete their blocks)
    // searching all of [0, lanes) in full chunks, from the second such pixel on. Empty if none.
    int steadyBegin = width, steadyEnd = -1;
    const int steadyChunks = g.chunk > 0 ? lanes / g.chunk : 0;
    for (int x = xFirst; x <= xLast; ++x) {
        const int c = x + half;
        const bool full = firstOf[x] == 0 && lastOf[x] == lanes - 1 && columnBeginOf[c] == 0 && columnEndOf[c] == lanes;
        if (full && steadyEnd < 0 && x > xFirst && firstOf[x - 1] == 0 && lastOf[x - 1] == lanes - 1)
            steadyBegin = x;
        if (full && steadyBegin <= x)
            steadyEnd = x;
        if (!full && steadyBegin <= x)
            break;
    }

    // Pixel p's smallest left-right candidate; the cost rows of p - reach .. p + reach are in the
    // ring. Pixel p itself at its best is always one.
    const auto gather = [=](int p) __attribute__((always_inline)) {
        const int b = bestIndex[p];
        if (b < 0)
            return;
        const int d = dmax - b;
        int smallest = costRow(p)[b];
        const int eLow = std::max(std::max(-reach, minDisparity - d), xFirst - p);
        const int eHigh = std::min(std::min(reach, dmax - d), xLast - p);
        for (int e = eLow; e <= eHigh; ++e) {
            const int x2 = p + e, k2 = b - e;
            if (k2 >= firstOf[x2] && k2 <= lastOf[x2])
                smallest = std::min(smallest, int(costRow(x2)[k2]));
        }
        candidateMin[p] = smallest;
    };

    // The winner of pixel x (its costs in the ring), or bestIndex[x] = -1.
    const auto decide = [=](int x, const Cost *costs, int minCost) __attribute__((always_inline)) {
        bestIndex[x] = -1;
        if (texture[x] < textureThreshold)
            return;
        const int first = firstOf[x], last = lastOf[x];
        // Uniqueness as StereoBM: every cost more than one index away from the best must exceed
        // best + best * ratio / 100; the hits at or below that span at most 3.
        const bool unique = uniquenessRatio > 0;
        const int threshold = minCost + minCost * uniquenessRatio / 100;
        int hitFirst = -1, hitLast = -1;
        Kernel::hits(costs, chunkBeginOf[x], chunkEndOf[x], first, last, threshold, hitFirst, hitLast);
        if (hitFirst < 0)
            return; // cannot happen: the best itself is a hit
        int b = hitFirst;
        if (unique) {
            if (hitLast - hitFirst > 2)
                return;
            while (costs[b] != minCost) // ties go to the larger disparity (smaller index), as StereoBM
                ++b;
            if (hitFirst < b - 1 || hitLast > b + 1)
                return;
        }
        // The parabola through the neighbours is fitted for the pixels that pass the left-right
        // check only, after the row: a division per pixel, kept off the sweep.
        const bool inner = b > first && b < last;
        const int p = inner ? costs[b + 1] : 0, n = inner ? costs[b - 1] : 0;
        bestIndex[x] = b;
        parabolaNumerator[x] = p - n;
        parabolaDenominator[x] = inner ? p + n - 2 * int(costs[b]) + std::abs(p - n) : 0;
    };

    // Column sums and texture of the band's first row, summed over its block rows.
    for (int c = 0; c < width; ++c)
        std::fill(sums + c * lanes + columnBeginOf[c], sums + c * lanes + columnEndOf[c], Cost(0));
    for (int y = y0 - half; y <= y0 + half; ++y) {
        const uchar *l = left.ptr<uchar>(y), *r = right.ptr<uchar>(y) + rightOffset;
        for (int c = 0; c < width; ++c) {
            if (columnBeginOf[c] < columnEndOf[c])
                Kernel::addColumn(sums + c * lanes, r + c, l[c], columnBeginOf[c], columnEndOf[c]);
            textureColumns[c] += std::abs(int(l[c]) - preFilterCap);
        }
    }

    for (int y = y0; y < y1; ++y) {
        const uchar *const leftIn = left.ptr<uchar>(std::min(y + half, height - 1));
        const uchar *const leftOut = left.ptr<uchar>(std::max(y - half - 1, 0));
        const uchar *const rightIn = right.ptr<uchar>(std::min(y + half, height - 1)) + rightOffset;
        const uchar *const rightOut = right.ptr<uchar>(std::max(y - half - 1, 0)) + rightOffset;
        const bool update = y > y0;

        if (update) {
            for (int c = 0; c < width; ++c)
                textureColumns[c] += std::abs(int(leftIn[c]) - preFilterCap) - std::abs(int(leftOut[c]) - preFilterCap);
        }
        if (xFirst <= xLast) {
            int t = 0;
            for (int c = xFirst - half; c <= xFirst + half; ++c)
                t += textureColumns[c];
            texture[xFirst] = t;
            for (int x = xFirst + 1; x <= xLast; ++x) {
                t += textureColumns[x + half] - textureColumns[x - half - 1];
                texture[x] = t;
            }
        }
        if (leftRight)
            std::fill(rightBest, rightBest + width + lanes, Cost(Kernel::kMax));

        // Pixel x's winner, then the left-right candidates of the pixel whose neighbours are now
        // all decided.
        const auto finish = [=](int x) __attribute__((always_inline)) {
            decide(x, costRow(x), rowMin[x]);
            if (leftRight && x - reach >= xFirst)
                gather(x - reach);
        };
        // The middle of the row in one go, for the chunk counts it is built for.
        const auto steady = [=]<bool Update, bool LeftRight>() -> bool {
            if constexpr (Kernel::kSteady) {
                const auto done = [=](int x, int minCost) __attribute__((always_inline)) {
                    rowMin[x] = minCost;
                    if (x - kDecideLag >= xFirst)
                        finish(x - kDecideLag);
                };
                const auto run = [&]<int N>() {
                    Kernel::template advanceSteady<N, Update, LeftRight>(sums, lanes, half, leftIn, leftOut, rightIn,
                                                                         rightOut, rightBest, steadyBegin, steadyEnd,
                                                                         costRow, done);
                };
                switch (steadyChunks) {
                case 2: run.template operator()<2>(); return true;
                case 4: run.template operator()<4>(); return true;
                case 8: run.template operator()<8>(); return true;
                default: return false;
                }
            }
            return false;
        };
        // Instantiated per (update, left-right) so that the kernel step inlines into the sweep.
        const auto sweep = [=]<bool Update, bool LeftRight>() {
            for (int c = 0; c < width; ++c) {
                const int x = c - half; // the block centred here now has all its column sums
                if constexpr (Kernel::kSteady) {
                    if (x == steadyBegin && steady.template operator()<Update, LeftRight>()) {
                        c = steadyEnd + half; // on from the pixel after
                        continue;
                    }
                }
                const bool searched = x >= xFirst && x <= xLast;
                if (!searched && (!Update || columnBeginOf[c] >= columnEndOf[c]))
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
                step.columnBegin = columnBeginOf[c];
                step.columnEnd = columnEndOf[c];
                if (!searched) {
                    step.blockBegin = step.blockEnd = step.columnBegin;
                    Kernel::template advance<Update, LeftRight>(step);
                    continue;
                }
                Cost *costs = costRow(x);
                step.costs = costs;
                step.previous = x > xFirst ? costRow(x - 1) : costs;
                step.blockBegin = chunkBeginOf[x];
                step.blockEnd = chunkEndOf[x];
                step.initEnd = x > xFirst ? chunkBeginOf[x - 1] : chunkEndOf[x];
                step.first = firstOf[x];
                step.last = lastOf[x];
                step.rightBest = rightBest + x;
                rowMin[x] = Kernel::template advance<Update, LeftRight>(step);
                // A pixel's winner is searched kDecideLag pixels later, after the costs of the
                // pixels between are issued: its chain of dependent steps then overlaps them.
                if (x - kDecideLag >= xFirst)
                    finish(x - kDecideLag);
            }
            for (int x = std::max(xLast - kDecideLag + 1, xFirst); x <= xLast; ++x)
                finish(x);
        };
        if (update)
            leftRight ? sweep.template operator()<true, true>() : sweep.template operator()<true, false>();
        else
            leftRight ? sweep.template operator()<false, true>() : sweep.template operator()<false, false>();
        if (leftRight) {
            for (int p = std::max(xLast - reach + 1, xFirst); p <= xLast; ++p)
                gather(p);
        }

        short *out = output.ptr<short>(y);
        for (int x = xFirst; x <= xLast; ++x) {
            const int b = bestIndex[x];
            if (b < 0)
                continue;
            // The right pixel this one lands on must have its own best match (over the same
            // costs) within disp12MaxDiff of ours.
            if (leftRight && candidateMin[x] != rightBest[x + b])
                continue;
            // StereoBM's fixed-point parabola. In double, the quotient is exactly the integer one
            // (|quotient| <= 256, far from rounding up to the next integer), and cheaper.
            const int denominator = parabolaDenominator[x];
            const int offset = denominator != 0 ? static_cast<int>(double(parabolaNumerator[x] * 256) / double(denominator)) : 0;
            out[x] = static_cast<short>(((dmax - b) * 256 + offset + 15) >> 4);
        }
    }
}

} // namespace
} // namespace stereoavoid
