#include "core/decision/FloorModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace stereoavoid {

namespace {
constexpr double kRadian = std::numbers::pi / 180.0;
} // namespace

FloorLine floorLine(const FloorGeometry &geometry, const CameraMount &mount)
{
    const double k = geometry.baselineM / mount.heightM, theta = mount.pitchDeg * kRadian;
    return {k * std::cos(theta), k * geometry.focalPx * std::sin(theta)};
}

CameraMount mountOfLine(const FloorGeometry &geometry, const FloorLine &line)
{
    return {geometry.baselineM / std::hypot(line.a, line.b / geometry.focalPx),
            std::atan2(line.b, geometry.focalPx * line.a) / kRadian};
}

double floorDisparity(const FloorGeometry &geometry, const CameraMount &mount, double row)
{
    return floorLine(geometry, mount).at(row, geometry.cy);
}

FloorProfile floorProfile(const FloorGeometry &geometry, const CameraMount &mount, int rows, double tolerancePx)
{
    FloorProfile profile;
    profile.tolerance = static_cast<float>(tolerancePx);
    if (!(mount.heightM > 0.0) || !(geometry.focalPx > 0.0) || !(geometry.baselineM > 0.0) || rows <= 0)
        return profile;
    profile.disparity.resize(static_cast<std::size_t>(rows));
    for (int v = 0; v < rows; ++v) {
        const double d = floorDisparity(geometry, mount, v);
        profile.disparity[std::size_t(v)] = d > 0.0 ? static_cast<float>(d) : std::numeric_limits<float>::quiet_NaN();
    }
    return profile;
}

cv::Mat1b floorMask(const DisparityMap &map, const FloorProfile &floor)
{
    cv::Mat1b mask(map.pixels.size(), uchar(0));
    if (floor.empty())
        return mask;
    for (int y = 0; y < map.height() && y < int(floor.disparity.size()); ++y) {
        const float *row = map.pixels.ptr<float>(y);
        uchar *out = mask.ptr<uchar>(y);
        for (int x = std::max(0, map.blindColumns); x < map.width(); ++x)
            out[x] = floor.isFloor(y, row[x]) ? 255 : 0;
    }
    return mask;
}

} // namespace stereoavoid
