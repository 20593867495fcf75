#pragma once

#include "core/decision/GroundParameters.h"
#include "core/disparity/DisparityMap.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// The rectified left camera's geometry that the floor's disparity needs, at the processed size.
struct FloorGeometry {
    double focalPx = 0.0;   // f
    double baselineM = 0.0; // B
    double cy = 0.0;        // principal row
    bool operator==(const FloorGeometry &) const = default;
};

// SPEC 4b's floor as a line of the v-disparity image: d_floor(v) = (B / h) (f sin(theta) + (v - cy)
// cos(theta)) = a (v - cy) + b, with a = B cos(theta) / h px per row and b = B f sin(theta) / h.
struct FloorLine {
    double a = 0.0;
    double b = 0.0;
    double at(double row, double cy) const { return a * (row - cy) + b; }
};

FloorLine floorLine(const FloorGeometry &geometry, const CameraMount &mount);
// The mount of a line, its inverse: tan(theta) = b / (f a), h = B / hypot(a, b / f).
CameraMount mountOfLine(const FloorGeometry &geometry, const FloorLine &line);

// The floor's disparity on row v of a camera at `mount`; 0 or less where the row sees no floor.
double floorDisparity(const FloorGeometry &geometry, const CameraMount &mount, double row);

// The floor of one frame, row by row, and how close a pixel must be to it to be floor.
struct FloorProfile {
    std::vector<float> disparity; // per row of the map; NaN where the row sees no floor
    float tolerance = 3.0f;

    bool empty() const { return disparity.empty(); }
    // A valid pixel with |d - d_floor(row)| <= tolerance. NaN (invalid) is never floor.
    bool isFloor(int row, float d) const
    {
        return row >= 0 && row < int(disparity.size()) && std::abs(d - disparity[std::size_t(row)]) <= tolerance;
    }
};

// How one frame told the floor apart (SPEC 4b).
struct GroundOutcome {
    GroundMode mode = GroundMode::Off;
    std::optional<CameraMount> mount; // the mount used: given, the source's, or fitted
    bool fitted = false;              // fit: this frame's fit succeeded (else the given mount)
    FloorProfile floor;               // empty when off or unavailable
    // Why a requested mode could not run (no calibration, no mount): the floor then counts
    // as obstacles, the safe side.
    std::string unavailable;
};

FloorProfile floorProfile(const FloorGeometry &geometry, const CameraMount &mount, int rows, double tolerancePx);

// 255 where the map's pixel is floor, 0 elsewhere (for views and tests).
cv::Mat1b floorMask(const DisparityMap &map, const FloorProfile &floor);

} // namespace stereoavoid
