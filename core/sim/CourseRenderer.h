#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/sim/Course.h"

#include <opencv2/core.hpp>

#include <memory>

namespace stereoavoid {

// One rendered stereo pair and the exact ground truth of its left view (SPEC 4c).
struct RenderedFrame {
    cv::Mat left, right; // CV_8UC1, rectified
    cv::Mat disparity;   // CV_32FC1, ground truth of the left view: f B / Z, 0 for sky (valid)
    cv::Mat objectId;    // CV_32SC1: kSkyId, kFloorId, or 1 + index into course.objects
};

inline constexpr int kSkyId = -1;
inline constexpr int kFloorId = 0;
// Surfaces farther than this (depth along the optical axis) are sky: d = 0 (SPEC 4c).
inline constexpr double kMaxSurfaceDepthM = 50.0;

// Ray-casts a course for a robot pose: an ideal rectified pinhole pair whose ray of pixel (u, v)
// passes through the pixel's centre, ((u + 0.5 - W/2) / f, (v + 0.5 - H/2) / f, 1) in camera
// coordinates (x right, y down, z forward). The left camera stands at the robot's (x, y),
// camera.height_m above the floor, pitched down by camera.pitch_deg, looking along the heading;
// the right one camera.baseline_m to its right. Each view is its own ray cast.
//
// Textures are fixed to the world, so the same point has the same grey in both views: noise is
// value noise in three octaves (1.5, 6 and 24 cm cells) hashed from the seed, the surface and the
// cell; checker has 10 cm squares; plain is one grey per surface. An octave finer than the
// pixel's footprint along the baseline fades out (as a real lens and sensor average it away), the
// footprint measured from the left camera for both views so that it too is a property of the
// point. A fixed light shades each face (by its normal only, never by the view). The sky is noise
// on the cube-map coordinates of the viewing direction: at infinity, the same in both views.
//
// Deterministic: the same course, seed and pose give byte-identical images, whatever the thread
// count (every pixel is computed on its own, no reductions). Rows are rendered in parallel with
// cv::parallel_for_. Objects are culled per image column and band of rows by the bearings
// under which their footprints are seen, and skipped where something nearer was hit already, so
// that 200 thin posts cost about as much as a few walls.
class CourseRenderer
{
public:
    explicit CourseRenderer(Course course);
    ~CourseRenderer();
    CourseRenderer(const CourseRenderer &other);
    CourseRenderer &operator=(const CourseRenderer &other);
    CourseRenderer(CourseRenderer &&other) noexcept;
    CourseRenderer &operator=(CourseRenderer &&other) noexcept;

    // Thread-safe. The frame's images are the caller's: a frame's memory is rendered into again
    // only after every copy of its images outside the renderer has been released (fresh images
    // would cost a page fault per 4 KB, a quarter of a render on a virtual machine).
    RenderedFrame render(const Pose2 &pose) const;
    const Course &course() const { return m_course; }

private:
    struct FramePool;
    void renderInto(const Pose2 &pose, RenderedFrame &frame) const;

    Course m_course;
    std::unique_ptr<FramePool> m_pool;
};

// The course's camera as a calibration: an ideal rectified pair, K1 = K2 = [f 0 cx; 0 f cy; 0 0 1]
// with cx = W/2 - 0.5 and cy = H/2 - 0.5 (the rays pass through pixel centres, which OpenCV puts
// at whole coordinates), no distortion, R = I, T = (-B, 0, 0), R1 = R2 = I, P1 = [K | 0],
// P2 = [K | (-f B, 0, 0)] and Q as cv::stereoRectify gives it; so Z = f B / d. Source: course.source.
StereoCalibration courseCalibration(const Course &course);

} // namespace stereoavoid
