#include "core/calibration/triclops/TriclopsWarp.h"

#include "core/calibration/triclops/TriclopsGeometry.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

namespace stereoavoid {

// ---- The B-spline warps ----------------------------------------------------------------------

namespace {

constexpr double kKnotTolerance = 1e-6; // the file writes knots with 6 digits


std::string warpName(const TriclopsWarp &warp)
{
    return "warp " + std::to_string(warp.id) + (warp.description.empty() ? "" : " (" + warp.description + ")");
}

std::string cameraName(const TriclopsCalibration &calibration, const TriclopsCamera &camera)
{
    const char *side = &camera == calibration.rightCamera() ? " (right)"
        : &camera == calibration.leftCamera()               ? " (left)"
                                                            : "";
    return "camera " + std::to_string(camera.id) + side;
}

std::expected<void, std::string> checkKnots(const std::vector<double> &knots, int coefficients, const char *axis,
                                            const std::string &where)
{
    const std::size_t expected = static_cast<std::size_t>(coefficients) + 4;
    if (knots.size() != expected)
        return std::unexpected(where + ": " + std::to_string(knots.size()) + " knots in Knots" + axis + ", "
                               + std::to_string(coefficients) + " coefficients need " + std::to_string(expected)
                               + " (a cubic B-spline has coefficients + 4 knots)");
    if (!std::is_sorted(knots.begin(), knots.end()))
        return std::unexpected(where + ": the knots in Knots" + axis + " decrease");
    // Clamped over the normalised image: four knots at 0 and four at 1, so that the surface
    // reaches the image's edges with its outer coefficients.
    for (int k = 0; k < 4; ++k) {
        if (std::abs(knots[std::size_t(k)]) > kKnotTolerance || std::abs(knots[expected - 1 - std::size_t(k)] - 1.0) > kKnotTolerance)
            return std::unexpected(where + ": Knots" + axis + " is not clamped over 0..1 (four knots at 0 and four at 1)");
    }
    return {};
}

// The weights at the pixel centres of a row or column of `pixels`.
std::vector<CubicSplineWeights> weightsAtPixels(const std::vector<double> &knots, int pixels)
{
    std::vector<CubicSplineWeights> out(static_cast<std::size_t>(pixels));
    for (int p = 0; p < pixels; ++p)
        out[std::size_t(p)] = cubicSplineWeights(knots, (p + 0.5) / pixels);
    return out;
}

// A warp prepared for a whole image: the basis weights of every column and row, computed once.
// A row's coefficients are first combined over y (coefficientsX values), leaving four
// multiply-adds a pixel.
class WarpSampler
{
public:
    WarpSampler(const TriclopsWarp &warp, ImageSize size)
        : m_warp(warp)
        , m_columns(weightsAtPixels(warp.knotsX, size.width))
        , m_rows(weightsAtPixels(warp.knotsY, size.height))
        , m_rowValues(static_cast<std::size_t>(warp.coefficientsX))
    {
    }

    void startRow(int y)
    {
        const CubicSplineWeights &w = m_rows[std::size_t(y)];
        const std::size_t ny = static_cast<std::size_t>(m_warp.coefficientsY);
        for (std::size_t i = 0; i < m_rowValues.size(); ++i) {
            const double *c = m_warp.coefficients.data() + i * ny + std::size_t(w.first);
            m_rowValues[i] = w.weights[0] * c[0] + w.weights[1] * c[1] + w.weights[2] * c[2] + w.weights[3] * c[3];
        }
    }

    double at(int x) const
    {
        const CubicSplineWeights &w = m_columns[std::size_t(x)];
        const double *r = m_rowValues.data() + w.first;
        return w.weights[0] * r[0] + w.weights[1] * r[1] + w.weights[2] * r[2] + w.weights[3] * r[3];
    }

private:
    const TriclopsWarp &m_warp;
    std::vector<CubicSplineWeights> m_columns;
    std::vector<CubicSplineWeights> m_rows;
    std::vector<double> m_rowValues;
};

// The X and Y warps of a camera in one direction, checked.
std::expected<std::pair<const TriclopsWarp *, const TriclopsWarp *>, std::string>
cameraWarps(const TriclopsCalibration &calibration, const TriclopsCamera &camera, TriclopsWarpDirection direction)
{
    const bool forward = direction == TriclopsWarpDirection::RectifiedToRaw;
    const int ids[2] = {forward ? camera.warpX : camera.inverseWarpX, forward ? camera.warpY : camera.inverseWarpY};
    const TriclopsWarp *warps[2] = {nullptr, nullptr};
    for (int axis = 0; axis < 2; ++axis) {
        const std::string what = std::string(forward ? "forward " : "inverse ") + (axis == 0 ? "X" : "Y") + " warp";
        if (ids[axis] < 0)
            return std::unexpected(calibration.source + ": " + cameraName(calibration, camera) + " has no " + what + " ("
                                   + (forward ? "Warp" : "IWarp") + " x y)");
        warps[axis] = calibration.warp(ids[axis]);
        if (!warps[axis])
            return std::unexpected(calibration.source + ": " + cameraName(calibration, camera) + " names " + what + " "
                                   + std::to_string(ids[axis]) + ", which the file does not hold");
        if (auto ok = checkTriclopsWarp(*warps[axis], calibration.source); !ok)
            return std::unexpected(ok.error());
    }
    return std::pair{warps[0], warps[1]};
}

// Point Grey's warps as the rectification of a StereoCalibration: the forward maps of the
// left and right cameras.
class TriclopsRectification final : public RectificationWarp
{
public:
    TriclopsRectification(TriclopsCalibration calibration, std::string fileText)
        : m_calibration(std::move(calibration))
        , m_fileText(std::move(fileText))
    {
    }

    std::expected<RectificationMaps, std::string> maps(Camera camera, ImageSize size) const override
    {
        const TriclopsCamera *c = camera == Camera::Left ? m_calibration.leftCamera() : m_calibration.rightCamera();
        if (!c)
            return std::unexpected(m_calibration.source + ": no " + (camera == Camera::Left ? "left" : "right") + " camera");
        return triclopsWarpMaps(m_calibration, *c, size, TriclopsWarpDirection::RectifiedToRaw);
    }

    const std::string &fileText() const override { return m_fileText; }

private:
    const TriclopsCalibration m_calibration;
    const std::string m_fileText;
};

} // namespace

CubicSplineWeights cubicSplineWeights(const std::vector<double> &knots, double u)
{
    CubicSplineWeights out;
    const int n = static_cast<int>(knots.size()) - 4; // the number of basis functions
    if (n < 4)
        return out;
    const double low = knots[3], high = knots[std::size_t(n)];
    u = u > low ? std::min(u, high) : low; // NaN too: never a span outside the knots
    // The span k with knots[k] <= u < knots[k + 1], 3 <= k <= n - 1; at the domain's end the last
    // non-empty span, whose last function is 1 there.
    int k = 0;
    if (u >= high) {
        k = n - 1;
        while (k > 3 && !(knots[std::size_t(k)] < knots[std::size_t(k) + 1]))
            --k;
    } else {
        k = static_cast<int>(std::upper_bound(knots.begin() + 3, knots.begin() + n + 1, u) - knots.begin()) - 1;
    }
    // Cox-de Boor, raised from degree 0 to 3 in place (The NURBS Book, A2.2).
    std::array<double, 4> &N = out.weights;
    std::array<double, 4> left{}, right{};
    N[0] = 1.0;
    for (int j = 1; j <= 3; ++j) {
        left[std::size_t(j)] = u - knots[std::size_t(k + 1 - j)];
        right[std::size_t(j)] = knots[std::size_t(k + j)] - u;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            const double span = right[std::size_t(r + 1)] + left[std::size_t(j - r)];
            const double t = span > 0.0 ? N[std::size_t(r)] / span : 0.0;
            N[std::size_t(r)] = saved + right[std::size_t(r + 1)] * t;
            saved = left[std::size_t(j - r)] * t;
        }
        N[std::size_t(j)] = saved;
    }
    out.first = k - 3;
    return out;
}

std::expected<void, std::string> checkTriclopsWarp(const TriclopsWarp &warp, const std::string &file)
{
    const std::string where = file + ": " + warpName(warp);
    if (warp.coefficientsX < 4 || warp.coefficientsY < 4)
        return std::unexpected(where + ": NumberCoefs " + std::to_string(warp.coefficientsX) + " "
                               + std::to_string(warp.coefficientsY) + " is too few for a cubic B-spline (4 4 at least)");
    const std::size_t expected = std::size_t(warp.coefficientsX) * std::size_t(warp.coefficientsY);
    if (warp.coefficients.size() != expected)
        return std::unexpected(where + ": " + std::to_string(warp.coefficients.size()) + " coefficients, NumberCoefs says "
                               + std::to_string(warp.coefficientsX) + "x" + std::to_string(warp.coefficientsY));
    if (auto ok = checkKnots(warp.knotsX, warp.coefficientsX, "X", where); !ok)
        return ok;
    if (auto ok = checkKnots(warp.knotsY, warp.coefficientsY, "Y", where); !ok)
        return ok;
    return {};
}

double evaluateTriclopsWarp(const TriclopsWarp &warp, double u, double v)
{
    const CubicSplineWeights wx = cubicSplineWeights(warp.knotsX, u);
    const CubicSplineWeights wy = cubicSplineWeights(warp.knotsY, v);
    const std::size_t ny = static_cast<std::size_t>(warp.coefficientsY);
    double sum = 0.0;
    for (std::size_t a = 0; a < 4; ++a) {
        const double *c = warp.coefficients.data() + (std::size_t(wx.first) + a) * ny + std::size_t(wy.first);
        sum += wx.weights[a] * (wy.weights[0] * c[0] + wy.weights[1] * c[1] + wy.weights[2] * c[2] + wy.weights[3] * c[3]);
    }
    return sum;
}

std::expected<RectificationMaps, std::string> triclopsWarpMaps(const TriclopsCalibration &calibration,
                                                               const TriclopsCamera &camera, ImageSize size,
                                                               TriclopsWarpDirection direction)
{
    const ImageSize sensor = calibration.sensorResolution;
    if (size.width <= 0 || size.height <= 0)
        return std::unexpected(calibration.source + ": no image size to make the rectification maps for (" + sizeText(size)
                               + ")");
    // The warps are normalised per axis: at another aspect ratio they would stretch the image.
    const double aspect = double(size.width) / size.height;
    const double sensorAspect = double(sensor.width) / sensor.height;
    if (std::abs(aspect - sensorAspect) > 0.01 * sensorAspect)
        return std::unexpected(calibration.source + ": the warps are for the " + sizeText(sensor)
                               + " sensor's aspect ratio, not for " + sizeText(size) + " images");
    auto warps = cameraWarps(calibration, camera, direction);
    if (!warps)
        return std::unexpected(warps.error());

    RectificationMaps maps;
    maps.size = size;
    const std::size_t pixels = std::size_t(size.width) * std::size_t(size.height);
    maps.x.resize(pixels);
    maps.y.resize(pixels);
    WarpSampler xs(*warps->first, size), ys(*warps->second, size);
    for (int y = 0; y < size.height; ++y) {
        xs.startRow(y);
        ys.startRow(y);
        float *outX = maps.x.data() + std::size_t(y) * std::size_t(size.width);
        float *outY = maps.y.data() + std::size_t(y) * std::size_t(size.width);
        for (int x = 0; x < size.width; ++x) {
            outX[x] = static_cast<float>(xs.at(x) * size.width - 0.5);
            outY[x] = static_cast<float>(ys.at(x) * size.height - 0.5);
        }
    }
    return maps;
}

std::expected<StereoCalibration, std::string> triclopsRawCalibration(const TriclopsCalibration &calibration,
                                                                     std::string fileText)
{
    auto geometry = triclopsRectifiedGeometry(calibration, calibration.sensorResolution);
    if (!geometry)
        return geometry;
    // Everything the maps need is checked now, so that a bad file fails when it is read rather
    // than at the first frame.
    const std::pair<const TriclopsCamera *, const char *> cameras[] = {
        {calibration.leftCamera(), "left camera (a BeginCamera block at Position -1 0 0)"},
        {calibration.rightCamera(), "right camera (a BeginCamera block at Position 0 0 0)"},
    };
    for (const auto &[camera, what] : cameras) {
        if (!camera)
            return std::unexpected(calibration.source + ": no " + what + ", whose warps would rectify its raw frames");
        if (auto warps = cameraWarps(calibration, *camera, TriclopsWarpDirection::RectifiedToRaw); !warps)
            return std::unexpected(warps.error());
    }
    geometry->source = calibration.source + " (Point Grey's factory calibration: its B-spline warps rectify raw "
        + sizeText(calibration.sensorResolution) + " frames)";
    geometry->warp = std::make_shared<const TriclopsRectification>(calibration, std::move(fileText));
    return geometry;
}

} // namespace stereoavoid
