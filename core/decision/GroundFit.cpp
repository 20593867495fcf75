#include "core/decision/GroundFit.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

// The floor is a line d = a (v - cy) + b in the v-disparity image (Labayrade et al. 2002). The
// line is searched in mount space, (ln h, pitch), where the bounds are a rectangle: a coarse grid
// over the whole rectangle, then a pattern search from the grid's best and from `start`. A
// candidate scores the valid pixels within the tolerance of its floor minus those farther than
// it (below the band in v-disparity), each read off the cumulative histogram of a row in one
// look-up. The winner is refined by an iteratively reweighted least-squares line (Huber, then
// Tukey) through one point per floor row: the exact mean disparity of the row's pixels near the
// line, weighted by their number. The line is turned back into a mount and the bounds checked.
//
// Why it is robust:
// - nothing is seen through the floor: on a row that sees the floor, every surface is at the
//   floor's depth or nearer, so its disparity is >= d_floor. A line above the floor (in d), such as
//   one through the facades along a street, has the floor and much else below it and is
//   penalised; the true floor has only mismatches below it.
// - an obstacle facing the camera is a vertical segment in v-disparity, which a line of a floor's
//   slope crosses in a few rows only (2 tolerance / a), while the floor lies on the line over every
//   row where it is seen;
// - the sky (d = 0) and anything at d <= max(tolerance, 1) px is left out of the histogram, so a
//   line cannot win by sweeping its horizon through the sky; invalid pixels (NaN) and the blind
//   band are never counted.
namespace stereoavoid {
namespace {

constexpr double kRadian = std::numbers::pi / 180.0;

// The v-disparity image leaves out d <= this: the sky is at d = 0 (a matcher leaves it near 0),
// and a floor pixel that close to the sky cannot be told from it anyway.
constexpr double kMinFloorDisparity = 1.0;
// Bins are at most 1 px wide and a third of the tolerance, so that the band of a candidate spans
// several bins; never finer than the matchers' 1/16 px.
constexpr double kMaxBinWidth = 1.0;
constexpr double kMinBinWidth = 1.0 / 16.0;
// A pixel farther than a candidate's floor costs it as much as one on it gains.
constexpr double kFartherPenalty = 1.0;
// The coarse grid: at most this many heights and pitches (the default rectangle is
// [h / 1.5, 1.5 h] x [pitch - 15, pitch + 15]).
constexpr int kCoarseSteps = 17;
// Rows scored per candidate: the coarse grid and the pattern search look at about this many rows,
// evenly spaced (a floor spans tens of rows at least); the least squares at all of them.
constexpr int kCoarseRows = 64;
constexpr int kRefineRows = 96;
constexpr int kMaxRefineIterations = 40;
// The pattern search stops when a step moves the floor by less than this share of the tolerance:
// the least squares finish the job.
constexpr double kRefineStopShare = 0.25;
// The robust line through the floor rows' means (robustLine): Huber's constant, and the smallest
// Tukey's constant may be, in px of a row's mean from the line. A floor row's mean is within a few
// tenths of a pixel of the floor; the rows where an obstacle's foot meets the floor are up to the
// tolerance off.
constexpr double kHuberPx = 0.5;
constexpr double kTukeyPx = 1.0;
constexpr int kHuberIterations = 2;
constexpr int kTukeyIterations = 3;
// The line is fitted to the mean of each floor row's pixels within a third of the tolerance (at
// least 1 px, at most the tolerance) of the last line, not within the whole tolerance: a wall
// beside the floor spreads over every disparity above the floor's on its row (nothing is seen
// through the floor), and the few of its pixels within the tolerance would all pull the mean up.
// The floor's own pixels are within a few tenths of a pixel of its line.
constexpr double kFitBandShare = 1.0 / 3.0;
constexpr double kMinFitBandPx = 1.0;
// Passes over the pixels: the first centres the fit bands on the floor, the second fits it.
constexpr int kPixelPasses = 2;
// Partial histograms per row, interleaved by column (see buildVDisparity).
constexpr int kLanes = 4;
// The v-disparity image counts every second column: a block matcher's map is smooth over its
// block (15 px by default), so a neighbour adds little but time. The final least squares, the
// inliers and the floor rows look at every column (the pixels farther than the floor are the
// histogram's, scaled up).
constexpr int kColumnStep = 2;

// When is the floor seen well enough (relative to the image, so that they hold at any size):
// - a floor row holds at least 1/50 of the usable width (W - blind columns) within the tolerance,
//   and at least 3 pixels;
// - at least 1/12 of the rows (and 10) are floor rows;
// - the floor holds at least 1/50 of the usable pixels;
// - the floor rows span a disparity range of more than 4 tolerances: a fronto-parallel obstacle
//   lies within the tolerance of a line over a range of 2 tolerances at most, so a wall alone
//   cannot pass for a floor;
// - fewer pixels lie farther than the floor (below its band) than on it.
constexpr int kRowWidthShare = 50;
constexpr int kMinRowPixels = 3;
constexpr int kRowsShare = 12;
constexpr int kMinRows = 10;
constexpr int kPixelsShare = 50;
constexpr double kMinSpanTolerances = 4.0;

using Line = FloorLine;

Line lineOf(const FloorGeometry &g, double logHeight, double pitchDeg)
{
    return floorLine(g, {std::exp(logHeight), pitchDeg});
}

// The v-disparity image as cumulative histograms: row v, column k holds the valid pixels of row v
// (of every kColumnStep-th column) with base <= d < base + k binWidth, so that the pixels of a band
// are two look-ups. Nothing below `base` is counted; the bins end where no bounded floor can reach.
struct VDisparity {
    cv::Mat1i cumulative; // rows x (bins + 1)
    double base = 0.0, binWidth = 1.0, inverseWidth = 1.0;
    int bins = 0;
    int firstRow = 0; // rows above it lie above every bounded floor's horizon and are not filled
    int rows = 0;
    std::vector<int> binOfColumn, laneCounts; // one row's scratch

    // Valid pixels of row v with base <= disparity < d, linear within a bin.
    double below(int v, double d) const
    {
        const double t = (d - base) * inverseWidth;
        if (t <= 0.0)
            return 0.0;
        const int *c = cumulative[v];
        if (t >= bins)
            return c[bins];
        const int k = static_cast<int>(t);
        return c[k] + (t - k) * (c[k + 1] - c[k]);
    }
};

// Kept per thread between frames: the histogram is a few hundred KB, and a fresh one would cost
// page faults on every frame.
VDisparity &scratch()
{
    thread_local VDisparity image;
    return image;
}

// The bounded search rectangle in (ln h, pitch) and how far one unit of each moves a floor.
struct SearchSpace {
    double logHMin = 0.0, logHMax = 0.0, pitchMin = 0.0, pitchMax = 0.0;
    // An upper bound of |d_floor| over the bounds and the rows: (B / h_min) hypot(f, y_max). It
    // also bounds |dd/d ln h| = |d| and |dd/d theta| (per radian), so it turns steps into pixels.
    double pixelsPerUnit = 0.0;

    double shift(double stepLogH, double stepPitchDeg) const
    {
        return pixelsPerUnit * std::max(stepLogH, stepPitchDeg * kRadian);
    }
    double clampLogH(double u) const { return std::clamp(u, logHMin, logHMax); }
    double clampPitch(double p) const { return std::clamp(p, pitchMin, pitchMax); }
};

// The largest f sin(theta) + y cos(theta) over the bounded pitches: R sin(theta + phi).
double largestFloorTerm(const FloorGeometry &g, const SearchSpace &s, double y)
{
    const double lo = s.pitchMin * kRadian, hi = s.pitchMax * kRadian;
    const double peak = std::numbers::pi / 2.0 - std::atan2(y, g.focalPx);
    if (peak >= lo && peak <= hi)
        return std::hypot(g.focalPx, y);
    return std::max(g.focalPx * std::sin(lo) + y * std::cos(lo), g.focalPx * std::sin(hi) + y * std::cos(hi));
}

// Fills the v-disparity image of the rows that some bounded floor can reach.
void buildVDisparity(const DisparityMap &map, const FloorGeometry &g, const SearchSpace &s, double tolerance,
                     double widestTolerance, VDisparity &vd)
{
    const int rows = map.height(), cols = map.width();
    vd.rows = rows;
    vd.base = std::max(tolerance, kMinFloorDisparity);
    vd.binWidth = std::clamp(tolerance / 3.0, kMinBinWidth, kMaxBinWidth);
    vd.inverseWidth = 1.0 / vd.binWidth;
    const double nearest = g.baselineM / std::exp(s.logHMin); // B / h_min
    const double top = nearest * largestFloorTerm(g, s, rows - 1 - g.cy) + widestTolerance;
    vd.bins = std::max(1, static_cast<int>(std::ceil((top - vd.base) * vd.inverseWidth)) + 1);
    // The largest floor disparity grows with the row (d(d_floor)/dv = (B / h) cos(theta) > 0).
    vd.firstRow = rows;
    for (int v = 0; v < rows; ++v) {
        if (nearest * largestFloorTerm(g, s, v - g.cy) + widestTolerance > vd.base) {
            vd.firstRow = v;
            break;
        }
    }
    vd.cumulative.create(rows, vd.bins + 1);
    if (vd.firstRow >= rows)
        return;

    // Per row: the bins of all columns first (a loop the compiler vectorises), then the counts in
    // kLanes partial histograms, column x into lane x % kLanes: a floor row puts most of its pixels
    // into one or two bins, and with one histogram every increment would wait for the last one.
    // A pixel outside [base, end) or NaN goes to a spare bin past the last.
    const int bins = vd.bins, stride = bins + 1;
    const float base = static_cast<float>(vd.base), inverse = static_cast<float>(vd.inverseWidth);
    const float spare = static_cast<float>(bins);
    const int first = std::clamp(map.blindColumns, 0, cols);
    const int columns = (cols - first + kColumnStep - 1) / kColumnStep;
    vd.binOfColumn.resize(static_cast<std::size_t>(columns));
    vd.laneCounts.resize(static_cast<std::size_t>(kLanes * stride));
    int *binOf = vd.binOfColumn.data();
    int *counts = vd.laneCounts.data();
    for (int v = vd.firstRow; v < rows; ++v) {
        const float *d = map.pixels[v] + first;
#pragma omp simd
        for (int x = 0; x < columns; ++x) {
            const float t = (d[kColumnStep * x] - base) * inverse;
            const int inside = (t >= 0.0f) & (t < spare); // NaN fails; bitwise: no branch
            binOf[x] = (x % kLanes) * stride + static_cast<int>(inside ? t : spare);
        }
        std::fill(vd.laneCounts.begin(), vd.laneCounts.end(), 0);
        int x = 0;
        for (; x + kLanes <= columns; x += kLanes) {
            ++counts[binOf[x]];
            ++counts[binOf[x + 1]];
            ++counts[binOf[x + 2]];
            ++counts[binOf[x + 3]];
        }
        for (; x < columns; ++x)
            ++counts[binOf[x]];
        int *c = vd.cumulative[v];
        int running = 0;
        c[0] = 0;
        for (int k = 0; k < bins; ++k) {
            running += counts[k] + counts[stride + k] + counts[2 * stride + k] + counts[3 * stride + k];
            c[k + 1] = running;
        }
    }
}

// Over every `rowStep`-th row, the valid pixels within `tolerance` of the line's floor minus those
// farther than it. Rows where the floor's disparity is <= 0 (above the horizon) add nothing.
double score(const VDisparity &vd, const Line &line, double cy, double tolerance, int rowStep)
{
    double total = 0.0;
    for (int v = vd.firstRow + (rowStep - 1) / 2; v < vd.rows; v += rowStep) {
        const double d = line.at(v, cy);
        if (d <= 0.0 || d + tolerance <= vd.base)
            continue;
        const double farther = vd.below(v, d - tolerance);
        total += vd.below(v, d + tolerance) - (1.0 + kFartherPenalty) * farther;
    }
    return total;
}

struct Candidate {
    double logH = 0.0, pitchDeg = 0.0;
};

double score(const VDisparity &vd, const FloorGeometry &g, const Candidate &c, double tolerance, int rowStep)
{
    return score(vd, lineOf(g, c.logH, c.pitchDeg), g.cy, tolerance, rowStep);
}

// Pattern search from `seed`: try the 8 neighbours one step away; move to the best, or halve the
// steps when the centre is best. The band widens with the step so that a step cannot jump over
// the floor.
Candidate refine(const VDisparity &vd, const FloorGeometry &g, const SearchSpace &s, Candidate seed, double stepLogH,
                 double stepPitch, double tolerance, int rowStep)
{
    Candidate best{s.clampLogH(seed.logH), s.clampPitch(seed.pitchDeg)};
    for (int i = 0; i < kMaxRefineIterations && s.shift(stepLogH, stepPitch) > kRefineStopShare * tolerance; ++i) {
        const double band = std::max(tolerance, 0.5 * s.shift(stepLogH, stepPitch));
        Candidate next = best;
        double top = score(vd, g, best, band, rowStep);
        for (int dh = -1; dh <= 1; ++dh) {
            for (int dp = -1; dp <= 1; ++dp) {
                if (dh == 0 && dp == 0)
                    continue;
                const Candidate c{s.clampLogH(best.logH + dh * stepLogH), s.clampPitch(best.pitchDeg + dp * stepPitch)};
                const double value = score(vd, g, c, band, rowStep);
                if (value > top) {
                    top = value;
                    next = c;
                }
            }
        }
        if (next.logH == best.logH && next.pitchDeg == best.pitchDeg) {
            stepLogH *= 0.5;
            stepPitch *= 0.5;
        }
        best = next;
    }
    return best;
}

// The pixels of a row near disparity d (and at least at `base`; NaN is never near): how many lie
// within the tolerance, and how many within the narrower fit band and the sum of their disparities.
struct BandCounts {
    int within = 0;
    int near = 0;
    double nearSum = 0.0;
};

BandCounts bandOfRow(const float *row, int columns, float d, float tolerance, float fitBand, float base)
{
    // Bounds first and bitwise ands: the loop must stay free of branches to be vectorised.
    const float lo = std::max(d - tolerance, base), hi = d + tolerance;
    const float nearLo = std::max(d - fitBand, base), nearHi = d + fitBand;
    int within = 0, near = 0;
    float sum = 0.0f;
#pragma omp simd reduction(+ : within, near, sum)
    for (int x = 0; x < columns; ++x) {
        const float value = row[x]; // NaN fails every comparison
        const int in = (value >= lo) & (value <= hi);
        const int close = (value >= nearLo) & (value <= nearHi);
        within += in;
        near += close;
        sum += close ? value : 0.0f;
    }
    return {within, near, sum};
}

// A floor row: the pixels within the tolerance of the line (`count`, what makes it a floor row and
// what the fit reports), and the mean of those within the fit band, which the line is fitted to,
// weighted by their number.
struct RowBand {
    int row = 0;
    int count = 0;
    int weight = 0;
    double mean = 0.0;
};

// The floor rows of a line: those holding at least `minRowPixels` pixels within the tolerance, with
// the exact mean of the pixels within the fit band (see kFitBandShare).
void floorRows(const DisparityMap &map, const VDisparity &vd, const Line &line, double cy, double tolerance,
               int minRowPixels, std::vector<RowBand> &out)
{
    out.clear();
    const int first = std::clamp(map.blindColumns, 0, map.width());
    const float fitBand = static_cast<float>(std::min(tolerance, std::max(kMinFitBandPx, kFitBandShare * tolerance)));
    for (int v = vd.firstRow; v < vd.rows; ++v) {
        const double d = line.at(v, cy);
        if (d <= 0.0 || d + tolerance <= vd.base)
            continue;
        const BandCounts c = bandOfRow(map.pixels[v] + first, map.width() - first, static_cast<float>(d),
                                       static_cast<float>(tolerance), fitBand, static_cast<float>(vd.base));
        if (c.within >= minRowPixels)
            out.push_back({v, c.within, c.near, c.near > 0 ? c.nearSum / c.near : d});
    }
}

// One weighted least-squares line through the rows' means, each weighted by its pixels and by
// `weight` of its residual from `line`; `line` itself when the rows do not determine one.
template <typename Weight>
Line weightedLine(const std::vector<RowBand> &rows, const Line &line, double cy, Weight weight)
{
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const RowBand &r : rows) {
        const double x = r.row - cy;
        const double w = r.weight * weight(std::abs(r.mean - line.at(r.row, cy)));
        sw += w;
        sx += w * x;
        sy += w * r.mean;
        sxx += w * x * x;
        sxy += w * x * r.mean;
    }
    const double det = sw * sxx - sx * sx;
    if (!(sw > 0.0) || !(det > 1e-9 * sw * sxx))
        return line;
    const double a = (sw * sxy - sx * sy) / det;
    return {a, (sy - a * sx) / sw};
}

// Iteratively reweighted least squares on the rows: Huber's weights first (bounded pull, from a line
// that may still be a fraction of the tolerance off), then Tukey's biweight, which gives no weight at
// all to rows more than c off: the feet of obstacles, whose rows lie within the tolerance of the
// floor but on a vertical segment, not on its line. c is 4.685 robust standard deviations of the
// rows' residuals (the median absolute residual x 1.4826), and at least kTukeyPx.
Line robustLine(const std::vector<RowBand> &rows, Line line, double cy)
{
    for (int i = 0; i < kHuberIterations; ++i)
        line = weightedLine(rows, line, cy, [](double r) { return r <= kHuberPx ? 1.0 : kHuberPx / r; });
    thread_local std::vector<double> residuals;
    for (int i = 0; i < kTukeyIterations && !rows.empty(); ++i) {
        residuals.clear();
        for (const RowBand &r : rows)
            residuals.push_back(std::abs(r.mean - line.at(r.row, cy)));
        const auto middle = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
        std::nth_element(residuals.begin(), middle, residuals.end());
        const double c = std::max(kTukeyPx, 4.685 * 1.4826 * *middle);
        line = weightedLine(rows, line, cy, [c](double r) {
            const double u = r / c;
            return u < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
        });
    }
    return line;
}

// The floor rows of a line as the v-disparity image sees them: counts from the histogram (of every
// kColumnStep-th column, scaled up) and means from the centres of the bins within the tolerance.
// Cheap, and biased by up to half a bin: good enough to centre the bands of floorRows.
void floorRowsOfHistogram(const VDisparity &vd, const Line &line, double cy, double tolerance, int minRowPixels,
                          std::vector<RowBand> &out)
{
    out.clear();
    for (int v = vd.firstRow; v < vd.rows; ++v) {
        const double d = line.at(v, cy);
        if (d <= 0.0 || d + tolerance <= vd.base)
            continue;
        const int first = std::max(0, static_cast<int>(std::ceil((d - tolerance - vd.base) * vd.inverseWidth - 0.5)));
        const int last = std::min(vd.bins - 1, static_cast<int>(std::floor((d + tolerance - vd.base) * vd.inverseWidth - 0.5)));
        const int *c = vd.cumulative[v];
        int n = 0;
        double sum = 0.0;
        for (int k = first; k <= last; ++k) {
            n += c[k + 1] - c[k];
            sum += (c[k + 1] - c[k]) * (vd.base + (k + 0.5) * vd.binWidth);
        }
        if (kColumnStep * n >= minRowPixels)
            out.push_back({v, kColumnStep * n, kColumnStep * n, sum / n});
    }
}

// The line through the floor rows near `line`: the robust line through the rows as the histogram
// sees them, then twice through the exact means of the rows' fit bands around the last line (a
// pass over the pixels each). `rows` is left holding the floor rows of the last pass: the support
// of the fitted line.
Line fitLine(const DisparityMap &map, const VDisparity &vd, Line line, double cy, double tolerance, int minRowPixels,
             std::vector<RowBand> &rows)
{
    floorRowsOfHistogram(vd, line, cy, tolerance, minRowPixels, rows);
    line = robustLine(rows, line, cy);
    for (int pass = 0; pass < kPixelPasses; ++pass) {
        floorRows(map, vd, line, cy, tolerance, minRowPixels, rows);
        line = robustLine(rows, line, cy);
    }
    return line;
}

bool withinBounds(const CameraMount &m, const CameraMount &given, double ratio, double pitchDeg)
{
    constexpr double eps = 1e-9;
    return m.heightM >= given.heightM / ratio * (1 - eps) && m.heightM <= given.heightM * ratio * (1 + eps)
        && m.pitchDeg >= given.pitchDeg - pitchDeg - eps && m.pitchDeg <= given.pitchDeg + pitchDeg + eps;
}

} // namespace

GroundFit fitGround(const DisparityMap &map, const FloorGeometry &geometry, const CameraMount &start,
                    const CameraMount &given, double tolerancePx, const GroundFitBounds &bounds)
{
    GroundFit fit;
    fit.mount = given;
    const double ratio = bounds.heightRatio >= 1.0 ? bounds.heightRatio : 1.0 / bounds.heightRatio;
    const double pitchBound = std::abs(bounds.pitchDeg);
    if (!(bounds.heightRatio > 0.0) || map.empty() || map.height() < 2 || !(geometry.focalPx > 0.0) || !(geometry.baselineM > 0.0)
        || !std::isfinite(geometry.cy) || !(given.heightM > 0.0) || !std::isfinite(given.pitchDeg)
        || !std::isfinite(ratio) || !std::isfinite(pitchBound) || !std::isfinite(tolerancePx)
        || map.blindColumns >= map.width())
        return fit;
    // A band of some width even at tolerance 0.
    const double tolerance = std::max(tolerancePx, 0.25);

    const int rows = map.height();
    SearchSpace s;
    s.logHMin = std::log(given.heightM / ratio);
    s.logHMax = std::log(given.heightM * ratio);
    s.pitchMin = std::max(-89.0, given.pitchDeg - pitchBound);
    s.pitchMax = std::min(89.0, given.pitchDeg + pitchBound);
    if (s.pitchMin > s.pitchMax)
        return fit;
    const double yMax = std::max(std::abs(geometry.cy), std::abs(rows - 1 - geometry.cy));
    s.pixelsPerUnit = geometry.baselineM / std::exp(s.logHMin) * std::hypot(geometry.focalPx, yMax);

    // The coarse grid: as many steps as keep a step's shift of the floor near the tolerance, at most
    // kCoarseSteps; its band is widened to half a step so that the floor falls in some cell's band.
    auto stepsFor = [&](double range) {
        const double pixels = s.pixelsPerUnit * range;
        return range > 0.0 ? std::clamp(static_cast<int>(std::ceil(pixels / tolerance)) + 1, 2, kCoarseSteps) : 1;
    };
    const int stepsH = stepsFor(s.logHMax - s.logHMin), stepsP = stepsFor((s.pitchMax - s.pitchMin) * kRadian);
    const double stepLogH = stepsH > 1 ? (s.logHMax - s.logHMin) / (stepsH - 1) : 0.0;
    const double stepPitch = stepsP > 1 ? (s.pitchMax - s.pitchMin) / (stepsP - 1) : 0.0;
    const double coarseBand = std::max(tolerance, 0.5 * s.shift(stepLogH, stepPitch));

    VDisparity &vd = scratch();
    buildVDisparity(map, geometry, s, tolerance, coarseBand, vd);
    if (vd.firstRow >= rows)
        return fit;

    const int usedRows = rows - vd.firstRow;
    const int coarseStep = std::max(1, usedRows / kCoarseRows), refineStep = std::max(1, usedRows / kRefineRows);
    Candidate coarse{s.logHMin, s.pitchMin};
    double coarseTop = 0.0;
    for (int i = 0; i < stepsH; ++i) {
        for (int j = 0; j < stepsP; ++j) {
            const Candidate c{s.logHMin + i * stepLogH, s.pitchMin + j * stepPitch};
            const double value = score(vd, geometry, c, coarseBand, coarseStep);
            if (value > coarseTop) {
                coarseTop = value;
                coarse = c;
            }
        }
    }
    if (!(coarseTop > 0.0))
        return fit;

    // Refine from the grid's best and from `start` (the last estimate), unless it is within a grid
    // step of it (both would end at the same floor), and keep the better at the tolerance itself.
    Candidate best = refine(vd, geometry, s, coarse, stepLogH, stepPitch, tolerance, refineStep);
    if (start.heightM > 0.0 && std::isfinite(start.pitchDeg)) {
        const Candidate seed{s.clampLogH(std::log(start.heightM)), s.clampPitch(start.pitchDeg)};
        if (std::abs(seed.logH - coarse.logH) > stepLogH || std::abs(seed.pitchDeg - coarse.pitchDeg) > stepPitch) {
            const Candidate fromStart = refine(vd, geometry, s, seed, stepLogH, stepPitch, tolerance, refineStep);
            if (score(vd, geometry, fromStart, tolerance, 1) > score(vd, geometry, best, tolerance, 1))
                best = fromStart;
        }
    }

    const int usableWidth = map.width() - std::max(0, map.blindColumns);
    const int minRowPixels = std::max(kMinRowPixels, usableWidth / kRowWidthShare);
    thread_local std::vector<RowBand> support;
    const Line line = fitLine(map, vd, lineOf(geometry, best.logH, best.pitchDeg), geometry.cy, tolerance,
                              minRowPixels, support);
    double inliers = 0.0, farther = 0.0;
    for (const RowBand &r : support) {
        inliers += r.count;
        farther += kColumnStep * vd.below(r.row, line.at(r.row, geometry.cy) - tolerance);
    }
    fit.inliers = static_cast<std::int64_t>(inliers);
    fit.rows = static_cast<int>(support.size());
    if (!(line.a > 0.0) || !std::isfinite(line.b) || support.empty())
        return fit;

    const CameraMount mount = mountOfLine(geometry, line);
    const double span = line.a * (support.back().row - support.front().row);
    const bool seenEnough = fit.rows >= std::max(kMinRows, rows / kRowsShare)
        && inliers >= static_cast<double>(usableWidth) * rows / kPixelsShare
        && span > kMinSpanTolerances * tolerance && farther < inliers;
    if (seenEnough && withinBounds(mount, given, ratio, pitchBound)) {
        fit.mount = mount;
        fit.fitted = true;
    }
    return fit;
}

namespace {
// The smoothing: an exponential average (weight of the newest fit) of innovations clipped to a
// gate, in ln h and in pitch. One outlier frame moves the estimate by at most weight x gate (1.5 %
// and 0.45 degrees); a real change (a ramp, a wrong first fit) is followed at that rate per frame
// until it is within the gate, then exponentially.
constexpr double kSmoothingWeight = 0.3;
constexpr double kGateLogHeight = 0.05; // about 5 % of the height
constexpr double kGatePitchDeg = 1.5;
} // namespace

CameraMount GroundTracker::update(const GroundFit &fit, const CameraMount &given)
{
    if (!fit.fitted || !(fit.mount.heightM > 0.0) || !std::isfinite(fit.mount.pitchDeg))
        return given;
    if (!m_estimate) {
        m_estimate = fit.mount;
        return *m_estimate;
    }
    const double logStep
        = std::clamp(std::log(fit.mount.heightM / m_estimate->heightM), -kGateLogHeight, kGateLogHeight);
    const double pitchStep = std::clamp(fit.mount.pitchDeg - m_estimate->pitchDeg, -kGatePitchDeg, kGatePitchDeg);
    m_estimate->heightM *= std::exp(kSmoothingWeight * logStep);
    m_estimate->pitchDeg += kSmoothingWeight * pitchStep;
    return *m_estimate;
}

} // namespace stereoavoid
