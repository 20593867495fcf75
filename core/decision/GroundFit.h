#pragma once

#include "core/decision/FloorModel.h"

#include <cstdint>
#include <optional>

namespace stereoavoid {

// How far the fitted mount may be from the given one: outside these bounds the fit has found
// something that is not this robot's floor, and the given mount is used instead.
struct GroundFitBounds {
    double heightRatio = 1.5; // height within [h / ratio, h * ratio] of the given h
    double pitchDeg = 15.0;   // pitch within the given pitch +- this
};

// One frame's estimate of the mount from its map (SPEC 4b).
struct GroundFit {
    CameraMount mount;       // the fitted mount; the given one when !fitted
    bool fitted = false;     // false: the floor was not seen well enough, or the fit left the bounds
    std::int64_t inliers = 0; // valid pixels within the tolerance of the fitted floor
    int rows = 0;             // rows that contributed to the line
};

// The floor line d = a (v - cy) + b fitted in the v-disparity image of the map (the histogram of
// disparities per row, Labayrade et al. 2002), searched around `start` and within `bounds` of
// `given`, then a = B cos(theta) / h and b = B f sin(theta) / h give the mount.
GroundFit fitGround(const DisparityMap &map, const FloorGeometry &geometry, const CameraMount &start,
                    const CameraMount &given, double tolerancePx, const GroundFitBounds &bounds = {});

// The fits of successive frames, smoothed so that one frame's fit does not make the floor jump.
class GroundTracker
{
public:
    // The mount to use for this frame: the smoothed estimate after a successful fit, the given
    // mount after a failed one (SPEC 4b: the fit falls back to the given values). A failed fit
    // leaves the smoothed estimate as it was.
    CameraMount update(const GroundFit &fit, const CameraMount &given);
    // The smoothed estimate, if any fit succeeded since the last reset: where the next fit starts.
    const std::optional<CameraMount> &estimate() const { return m_estimate; }
    void reset() { m_estimate.reset(); }

private:
    std::optional<CameraMount> m_estimate;
};

} // namespace stereoavoid
