#include "core/stereo/sad/SadBlockMatcher.h"

#include "core/base/GreyImage.h"
#include "core/stereo/StereoPairCheck.h"

#include "core/stereo/sad/SadBlockBand.h"

#include <opencv2/core/simd_intrinsics.hpp> // the build's own instruction set: SSE2 on plain x86-64
#include "core/stereo/sad/SadBlockKernel.h"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <climits>
#include <limits>

namespace stereoavoid {

void matchSadBandScalar(const SadBlockBand &band) { matchBand<ScalarKernel>(band); }

#if CV_SIMD
void matchSadBandBaseline(const SadBlockBand &band) { matchBand<VectorKernel>(band); }
int sadBaselineChunk() { return VectorKernel::kChunk; }
#else
void matchSadBandBaseline(const SadBlockBand &band) { matchBand<ScalarKernel>(band); }
int sadBaselineChunk() { return 0; }
#endif

namespace {

int alignDown(int v, int a) { return v / a * a; }
int alignUp(int v, int a) { return (v + a - 1) / a * a; }

// OpenCV StereoBM's horizontal Sobel pre-filter: [-1 0 1] x [1 2 1], reflected rows, capped to
// [0, 2 cap]; the first and last column, and the last row of an odd height, hold the cap.
void prefilterXSobel(const cv::Mat &src, cv::Mat &dst, int cap)
{
    const int width = src.cols, height = src.rows;
    for (int y = 0; y < height; ++y) {
        uchar *out = dst.ptr<uchar>(y);
        if (height % 2 == 1 && y == height - 1) {
            std::fill(out, out + width, static_cast<uchar>(cap));
            continue;
        }
        const uchar *r0 = src.ptr<uchar>(y > 0 ? y - 1 : std::min(1, height - 1));
        const uchar *r1 = src.ptr<uchar>(y);
        const uchar *r2 = src.ptr<uchar>(y < height - 1 ? y + 1 : std::max(height - 2, 0));
        out[0] = out[width - 1] = static_cast<uchar>(cap);
#pragma omp simd // the rows never overlap: vectorized without a run-time check
        for (int x = 1; x < width - 1; ++x) {
            const int v = (r0[x + 1] - r0[x - 1]) + 2 * (r1[x + 1] - r1[x - 1]) + (r2[x + 1] - r2[x - 1]);
            out[x] = static_cast<uchar>(std::clamp(v + cap, 0, 2 * cap));
        }
    }
}

// OpenCV StereoBM's normalised response: the centre cross weighed against the mean over a
// size x size window (replicated borders), in StereoBM's fixed point, capped to [0, 2 cap].
void prefilterNormalized(const cv::Mat &src, cv::Mat &dst, int size, int cap, std::vector<int> &buffer)
{
    const int width = src.cols, height = src.rows, half = size / 2;
    buffer.assign(std::size_t(width + 2 * (half + 1)), 0);
    int *columns = buffer.data() + half + 1;
    int scaleG = size * size / 8;
    const int scaleS = (1024 + scaleG) / (scaleG * 2);
    scaleG *= scaleS;

    const uchar *row0 = src.ptr<uchar>(0);
    for (int x = 0; x < width; ++x)
        columns[x] = row0[x] * (half + 2);
    for (int y = 1; y < half; ++y) {
        const uchar *row = src.ptr<uchar>(std::min(y, height - 1));
        for (int x = 0; x < width; ++x)
            columns[x] += row[x];
    }
    const auto capped = [cap](int v) { return static_cast<uchar>(std::clamp(v, -cap, cap) + cap); };
    for (int y = 0; y < height; ++y) {
        const uchar *top = src.ptr<uchar>(std::max(y - half - 1, 0));
        const uchar *bottom = src.ptr<uchar>(std::min(y + half, height - 1));
        const uchar *prev = src.ptr<uchar>(std::max(y - 1, 0));
        const uchar *curr = src.ptr<uchar>(y);
        const uchar *next = src.ptr<uchar>(std::min(y + 1, height - 1));
        uchar *out = dst.ptr<uchar>(y);
        for (int x = 0; x < width; ++x)
            columns[x] += bottom[x] - top[x];
        for (int x = 0; x <= half; ++x) {
            columns[-x - 1] = columns[0];
            columns[width + x] = columns[width - 1];
        }
        int sum = columns[0] * (half + 1);
        for (int x = 1; x <= half; ++x)
            sum += columns[x];
        out[0] = capped(((curr[0] * 5 + curr[1] + prev[0] + next[0]) * scaleG - sum * scaleS) >> 10);
        int x = 1;
        for (; x < width - 1; ++x) {
            sum += columns[x + half] - columns[x - half - 1];
            out[x] = capped(((curr[x] * 4 + curr[x - 1] + curr[x + 1] + prev[x] + next[x]) * scaleG - sum * scaleS) >> 10);
        }
        sum += columns[x + half] - columns[x - half - 1];
        out[x] = capped(((curr[x] * 5 + curr[x - 1] + prev[x] + next[x]) * scaleG - sum * scaleS) >> 10);
    }
}

// The widest kernel this CPU runs within limit bytes; the baseline's when nothing wider fits.
int vectorBytesWithin(int limit)
{
    if (limit >= 64 && sadAvx512Built() && cv::checkHardwareSupport(CV_CPU_AVX512_SKX))
        return 64;
    if (limit >= 32 && sadAvx2Built() && cv::checkHardwareSupport(CV_CPU_AVX2))
        return 32;
    return sadBaselineChunk();
}

void toPixels(const cv::Mat &fixedPoint, int minDisparity, DisparityMap &map, int rowBegin, int rowEnd)
{
    const short firstValid = static_cast<short>(minDisparity * 16);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int y = rowBegin; y < rowEnd; ++y) {
        const short *in = fixedPoint.ptr<short>(y);
        float *out = map.pixels.ptr<float>(y);
#pragma omp simd
        for (int x = 0; x < fixedPoint.cols; ++x)
            out[x] = in[x] < firstValid ? nan : static_cast<float>(in[x]) * (1.0f / 16.0f);
    }
}

} // namespace

SadBlockMatcher::SadBlockMatcher(const MatcherParameters &parameters)
{
    if (!setParameters(parameters))
        setParameters(MatcherParameters::defaultsFor(MatcherKind::Sad));
}

SadBlockMatcher::~SadBlockMatcher() = default;
SadBlockMatcher::SadBlockMatcher(const SadBlockMatcher &) = default;
SadBlockMatcher &SadBlockMatcher::operator=(const SadBlockMatcher &) = default;

std::expected<void, std::string> SadBlockMatcher::setParameters(const MatcherParameters &parameters)
{
    MatcherParameters p = parameters;
    p.kind = MatcherKind::Sad;
    if (auto valid = p.validate(); !valid)
        return valid;
    const auto oddIn = [](int v, int lo, int hi) { return v >= lo && v <= hi && v % 2 == 1; };
    if (!oddIn(p.blockSize, 5, 255))
        return std::unexpected("--block-size: " + std::to_string(p.blockSize)
                               + " is not allowed for block matching; allowed: an odd number from 5 to 255");
    if (p.range.numDisparities < 1)
        return std::unexpected("--num-disparities: " + std::to_string(p.range.numDisparities)
                               + " is not allowed; allowed: a positive number");
    if (!oddIn(p.preFilterSize, 5, 255))
        return std::unexpected("--pre-filter-size: " + std::to_string(p.preFilterSize)
                               + " is not allowed; allowed: an odd number from 5 to 255");
    if (p.preFilterCap < 1 || p.preFilterCap > 63)
        return std::unexpected("--pre-filter-cap: " + std::to_string(p.preFilterCap)
                               + " is out of range; allowed: 1 to 63");
    if (p.textureThreshold < 0)
        return std::unexpected("--texture-threshold: " + std::to_string(p.textureThreshold)
                               + " is out of range; allowed: 0 or more");
    if (p.uniquenessRatio < 0)
        return std::unexpected("--uniqueness-ratio: " + std::to_string(p.uniquenessRatio)
                               + " is out of range; allowed: 0 or more");
    if (p.speckleWindowSize < 0 || p.speckleRange < 0)
        return std::unexpected(std::string(p.speckleWindowSize < 0 ? "--speckle-window-size: " : "--speckle-range: ")
                               + std::to_string(std::min(p.speckleWindowSize, p.speckleRange))
                               + " is out of range; allowed: 0 or more");
    m_parameters = parameters;
    return {};
}

int SadBlockMatcher::widestVectorBytes() { return vectorBytesWithin(64); }

int SadBlockMatcher::blindColumns(const MatcherParameters &parameters, int width)
{
    return std::clamp(std::max(parameters.range.minDisparity, 0) + parameters.blockSize / 2, 0, std::max(width, 0));
}

void SadBlockMatcher::prefilter(const cv::Mat &grey, cv::Mat &out, int padLeft, int padRight, std::vector<int> &buffer)
{
    const int cap = m_parameters.preFilterCap;
    out.create(grey.rows, padLeft + grey.cols + padRight, CV_8U);
    // The padding reads as flat texture; only costs outside the searched range ever touch it.
    if (padLeft > 0)
        out.colRange(0, padLeft).setTo(cv::Scalar::all(cap));
    if (padRight > 0)
        out.colRange(padLeft + grey.cols, out.cols).setTo(cv::Scalar::all(cap));
    cv::Mat inner = out.colRange(padLeft, padLeft + grey.cols);
    if (m_parameters.preFilterType == PreFilter::XSobel)
        prefilterXSobel(grey, inner, cap);
    else
        prefilterNormalized(grey, inner, m_parameters.preFilterSize, cap, buffer);
}

std::expected<DisparityMap, std::string> SadBlockMatcher::compute(const cv::Mat &left, const cv::Mat &right)
{
    const MatcherParameters &p = m_parameters;
    if (auto valid = checkStereoPair(left, right, p.blockSize); !valid)
        return std::unexpected(valid.error());

    // The kernel: the widest vectors the CPU has within the limit, else plain C++; 16-bit costs
    // need 2 x cap x block^2 below SHRT_MAX.
    const int maxCost = 2 * p.preFilterCap * p.blockSize * p.blockSize;
    const bool vectors = m_useSimd && maxCost < SHRT_MAX;
    m_lastRunVectorBytes = vectors ? vectorBytesWithin(m_maxVectorBytes) : 0;

    SadBlockGeometry g;
    g.chunk = m_lastRunVectorBytes > 0 ? m_lastRunVectorBytes : 16;
    const int chunk = g.chunk;
    g.width = left.cols;
    g.height = left.rows;
    g.half = p.blockSize / 2;
    g.minDisparity = p.range.minDisparity;
    g.maxDisparity = p.range.maxDisparity();
    const int numDisparities = p.range.numDisparities;
    g.lanes = alignUp(numDisparities, chunk);
    g.padLeft = std::max(g.maxDisparity, 0);
    const int padRight = std::max(g.lanes - 1 - g.maxDisparity, 0);

    // Searched range per column: the block stays inside both images.
    const std::size_t w = std::size_t(g.width);
    for (std::vector<int> *v : {&m_firstIndex, &m_lastIndex, &m_chunkBegin, &m_chunkEnd, &m_columnBegin, &m_columnEnd})
        v->assign(w, 0);
    g.xFirst = g.width;
    g.xLast = -1;
    long long perRow = 0;
    for (int x = g.half; x < g.width - g.half; ++x) {
        const int dHigh = std::min(g.maxDisparity, x - g.half);
        const int dLow = std::max(g.minDisparity, x + g.half - (g.width - 1));
        if (dLow > dHigh)
            continue;
        perRow += dHigh - dLow + 1;
        g.xFirst = std::min(g.xFirst, x);
        g.xLast = x;
        m_firstIndex[std::size_t(x)] = g.maxDisparity - dHigh;
        m_lastIndex[std::size_t(x)] = g.maxDisparity - dLow;
        m_chunkBegin[std::size_t(x)] = alignDown(g.maxDisparity - dHigh, chunk);
        m_chunkEnd[std::size_t(x)] = alignUp(g.maxDisparity - dLow + 1, chunk);
    }
    // Column c feeds the blocks centred in [c - half, c + half] and leaves the one at c + half + 1.
    for (int c = 0; c < g.width && g.xFirst <= g.xLast; ++c) {
        const int lo = std::max(c - g.half, g.xFirst), hi = std::min(c + g.half + 1, g.xLast);
        if (lo > hi)
            continue;
        m_columnBegin[std::size_t(c)] = m_chunkBegin[std::size_t(hi)];
        m_columnEnd[std::size_t(c)] = m_chunkEnd[std::size_t(lo)];
    }
    g.first = m_firstIndex.data();
    g.last = m_lastIndex.data();
    g.chunkBegin = m_chunkBegin.data();
    g.chunkEnd = m_chunkEnd.data();
    g.columnBegin = m_columnBegin.data();
    g.columnEnd = m_columnEnd.data();

    // The two pre-filters, the fill and the conversion to pixels run on every thread as the
    // matching does: left serial, they would cap the speed-up of a second core.
    const cv::Mat &greyLeft = asGrey(left, m_greyLeft), &greyRight = asGrey(right, m_greyRight);
    cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range &range) {
        for (int i = range.start; i < range.end; ++i) {
            if (i == 0)
                prefilter(greyLeft, m_preLeft, 0, 0, m_normalizeBuffer);
            else
                prefilter(greyRight, m_preRight, g.padLeft, padRight, m_normalizeBufferRight);
        }
    }, 2);

    const short filtered = static_cast<short>((g.minDisparity - 1) * 16);
    m_fixedPoint.create(left.rows, left.cols, CV_16S);
    m_fixedPoint.setTo(cv::Scalar::all(filtered));

    const int rowBegin = g.half, rowEnd = g.height - g.half;
    const int rows = rowEnd - rowBegin;
    m_lastRunEvaluations = perRow * std::max(rows, 0);
    int bands = m_bandCount > 0 ? m_bandCount : std::max(cv::getNumThreads(), 1);
    bands = std::clamp(std::min(bands, rows / std::max(2 * p.blockSize, 1)), 1, 64);
    if (m_bands.size() < std::size_t(bands))
        m_bands.resize(std::size_t(bands));
    if (rows > 0 && g.xFirst <= g.xLast) {
        const auto match = m_lastRunVectorBytes == 0                      ? &matchSadBandScalar
                           : m_lastRunVectorBytes == sadBaselineChunk() ? &matchSadBandBaseline
                           : m_lastRunVectorBytes == 32                 ? &matchSadBandAvx2
                                                                        : &matchSadBandAvx512;
        cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range &range) {
            for (int i = range.start; i < range.end; ++i) {
                SadBlockBand band;
                band.geometry = &g;
                band.textureThreshold = p.textureThreshold;
                band.uniquenessRatio = p.uniquenessRatio;
                band.disp12MaxDiff = p.disp12MaxDiff;
                band.preFilterCap = p.preFilterCap;
                band.left = &m_preLeft;
                band.right = &m_preRight;
                band.y0 = rowBegin + rows * i / bands;
                band.y1 = rowBegin + rows * (i + 1) / bands;
                band.scratch = &m_bands[std::size_t(i)];
                band.output = &m_fixedPoint;
                match(band);
            }
        }, bands);
    }

    // Speckle range in pixels, as the parameter table has it (StereoSGBM's reading; StereoBM
    // itself reads the same number in 1/16 px).
    if (p.speckleWindowSize > 0)
        m_speckleFilter.apply(m_fixedPoint, filtered, p.speckleWindowSize, 16 * std::min(p.speckleRange, INT_MAX / 16));

    DisparityMap map;
    map.blindColumns = blindColumns(p, g.width);
    map.pixels.create(m_fixedPoint.rows, m_fixedPoint.cols);
    cv::parallel_for_(cv::Range(0, m_fixedPoint.rows), [&](const cv::Range &part) {
        toPixels(m_fixedPoint, g.minDisparity, map, part.start, part.end);
    }, 2);
    return map;
}

} // namespace stereoavoid
