#include "core/decision/WindowStats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stereoavoid {

namespace {

struct RunTotals {
    std::int64_t valid = 0;
    std::int64_t above = 0;
    std::int64_t floor = 0;
    double sum = 0.0;
};

// The largest float not above t, so that for any float d: d > t exactly when d > result.
float floatThreshold(double t)
{
    if (!(t < static_cast<double>(std::numeric_limits<float>::max())))
        return std::numeric_limits<float>::max();
    float f = static_cast<float>(t);
    if (static_cast<double>(f) > t)
        f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}

// One contiguous run of a row. NaN fails every comparison, so it is neither valid, above nor floor.
// The float partial sum covers one run of one row only (a few hundred values) and is
// then added in double, which keeps the total within about 1e-7 relative.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx2", "default")))
#endif
void accumulateRun(const float *values, int count, float threshold, RunTotals &totals)
{
    int valid = 0;
    int above = 0;
    float sum = 0.0f;
#pragma omp simd reduction(+ : valid, above, sum)
    for (int i = 0; i < count; ++i) {
        const float v = values[i];
        const bool known = (v == v);
        valid += known ? 1 : 0;
        above += (v > threshold) ? 1 : 0;
        sum += known ? v : 0.0f;
    }
    totals.valid += valid;
    totals.above += above;
    totals.sum += static_cast<double>(sum);
}

// The same on a row that sees the floor at disparity `floorD`: a pixel within `tolerance` of it
// is floor, counted as valid with disparity 0.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx2", "default")))
#endif
void accumulateRunWithFloor(const float *values, int count, float threshold, float floorD, float tolerance,
                            RunTotals &totals)
{
    int valid = 0;
    int above = 0;
    int floor = 0;
    float sum = 0.0f;
#pragma omp simd reduction(+ : valid, above, floor, sum)
    for (int i = 0; i < count; ++i) {
        const float v = values[i];
        const bool known = (v == v);
        const bool isFloor = std::fabs(v - floorD) <= tolerance;
        valid += known ? 1 : 0;
        floor += isFloor ? 1 : 0;
        above += (v > threshold && !isFloor) ? 1 : 0;
        sum += (known && !isFloor) ? v : 0.0f;
    }
    totals.valid += valid;
    totals.above += above;
    totals.floor += floor;
    totals.sum += static_cast<double>(sum);
}

} // namespace

std::string_view windowName(int index)
{
    switch (index) {
    case LeftWindow: return "left";
    case CenterWindow: return "center";
    case RightWindow: return "right";
    default: return "unknown";
    }
}

RowRange rowsOfBand(const Band &band, int height)
{
    const auto row = [height](double fraction) {
        const double clamped = std::clamp(fraction, 0.0, 1.0);
        return static_cast<int>(std::floor(clamped * height));
    };
    return RowRange{row(band.top), row(band.bottom)};
}

std::array<WindowStats, kWindowCount> windowColumns(int width)
{
    std::array<WindowStats, kWindowCount> windows{};
    for (int k = 0; k < kWindowCount; ++k) {
        // 64-bit products: k * W never overflows, and integer division is floor here.
        const auto begin = static_cast<int>(static_cast<std::int64_t>(k) * width / kWindowCount);
        const auto end = static_cast<int>(static_cast<std::int64_t>(k + 1) * width / kWindowCount);
        windows[k].x = begin;
        windows[k].width = end - begin;
    }
    return windows;
}

namespace {

// The band's totals of one map, per window.
std::array<RunTotals, kWindowCount> bandTotals(const DisparityMap &map, const FrameStats &stats, float t,
                                               const FloorProfile &floor)
{
    std::array<RunTotals, kWindowCount> totals{};
    for (int y = stats.rows.top; y < stats.rows.bottom; ++y) {
        const float *row = map.pixels.ptr<float>(y);
        const bool seesFloor = y < int(floor.disparity.size()) && floor.disparity[std::size_t(y)] > 0.0f;
        for (int k = 0; k < kWindowCount; ++k) {
            // Blind columns are invalid whatever the map holds there: nothing was searched.
            const int begin = std::max(stats.windows[k].x, stats.blindColumns);
            const int end = stats.windows[k].x + stats.windows[k].width;
            if (begin >= end)
                continue;
            if (seesFloor)
                accumulateRunWithFloor(row + begin, end - begin, t, floor.disparity[std::size_t(y)], floor.tolerance,
                                       totals[k]);
            else
                accumulateRun(row + begin, end - begin, t, totals[k]);
        }
    }
    return totals;
}

} // namespace

FrameStats computeWindowStats(const DisparityMap &map, double threshold, const Band &band, const FloorProfile &floor,
                              const DisparityMap *matched)
{
    FrameStats stats;
    stats.width = map.width();
    stats.height = map.height();
    stats.rows = rowsOfBand(band, map.height());
    stats.threshold = threshold;
    stats.blindColumns = std::clamp(map.blindColumns, 0, map.width());
    stats.windows = windowColumns(map.width());

    const float t = floatThreshold(threshold);
    const std::array<RunTotals, kWindowCount> totals = bandTotals(map, stats, t, floor);
    const bool ownMatch = matched == nullptr || matched == &map;
    CV_Assert(ownMatch || matched->pixels.size == map.pixels.size);
    const std::array<RunTotals, kWindowCount> raw = ownMatch ? totals : bandTotals(*matched, stats, t, floor);

    const std::int64_t rows = std::max(0, stats.rows.count());
    for (int k = 0; k < kWindowCount; ++k) {
        WindowStats &w = stats.windows[k];
        w.pixels = rows * w.width;
        w.valid = totals[k].valid;
        w.above = totals[k].above;
        w.floor = totals[k].floor;
        w.sum = totals[k].sum;
        w.filled = w.valid - raw[k].valid;
        w.filledFloor = w.floor - raw[k].floor;
        const int blindEnd = std::clamp(map.blindColumns, w.x, w.x + w.width);
        w.blind = rows * (blindEnd - w.x);
    }
    return stats;
}

double knownShare(const WindowStats &w)
{
    const std::int64_t matched = w.valid - w.filled, matchedFloor = w.floor - w.filledFloor;
    const std::int64_t seen = w.pixels - matchedFloor;
    return seen > 0 ? static_cast<double>(matched - matchedFloor) / static_cast<double>(seen) : 1.0;
}

WindowSummary summarize(const WindowStats &w, InvalidPolicy policy, double maxDisparity, double minKnown)
{
    const auto n = static_cast<double>(w.pixels);
    const auto v = static_cast<double>(w.valid);
    WindowSummary s;
    s.above = w.above;
    switch (policy) {
    case InvalidPolicy::Zero:
        s.mean = w.pixels > 0 ? w.sum / n : 0.0;
        s.fraction = w.pixels > 0 ? static_cast<double>(s.above) / n : 0.0;
        break;
    case InvalidPolicy::Exclude:
        if (w.valid == 0) {
            s.mean = std::numeric_limits<double>::infinity();
            s.fraction = 1.0; // nothing is known there: blocked
        } else {
            s.mean = w.sum / v;
            s.fraction = static_cast<double>(s.above) / v;
        }
        break;
    case InvalidPolicy::Obstacle:
        s.above = w.above + (w.pixels - w.valid);
        s.mean = w.pixels > 0 ? (w.sum + (n - v) * maxDisparity) / n : 0.0;
        s.fraction = w.pixels > 0 ? static_cast<double>(s.above) / n : 0.0;
        break;
    }
    s.known = knownShare(w);
    s.unknown = s.known < minKnown;
    return s;
}

} // namespace stereoavoid
