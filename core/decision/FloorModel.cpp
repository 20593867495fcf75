#include "core/decision/FloorModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace stereoavoid {

double floorDisparity(const FloorGeometry &geometry, const CameraMount &mount, double row)
{
    const double theta = mount.pitchDeg * std::numbers::pi / 180.0;
    return geometry.baselineM / mount.heightM
        * (geometry.focalPx * std::sin(theta) + (row - geometry.cy) * std::cos(theta));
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
