#pragma once

#include "core/base/SizeText.h"
#include "core/decision/FloorModel.h"

#include <Eigen/Core>

#include <expected>
#include <memory>
#include <string>
#include <vector>

namespace stereoavoid {

struct ImageSize {
    int width = 0;
    int height = 0;
    bool operator==(const ImageSize &) const = default;
};

inline std::string sizeText(ImageSize size)
{
    return sizeText(size.width, size.height);
}

// Pixel maps for cv::remap: for each pixel of the rectified image, row after row, the position
// (x, y in pixels) of the raw image it is sampled from.
struct RectificationMaps {
    ImageSize size;
    std::vector<float> x;
    std::vector<float> y;
};

// A rectification that is not a pinhole model with lens distortion, such as Point Grey's
// B-spline warps: it gives the maps itself. Immutable, so calibrations can share one.
class RectificationWarp
{
public:
    enum class Camera { Left, Right };

    virtual ~RectificationWarp() = default;
    // The maps of one camera for frames of `size` (raw and rectified alike). Errors name the
    // calibration file and what is wrong (a warp it lacks, a size it cannot serve).
    virtual std::expected<RectificationMaps, std::string> maps(Camera camera, ImageSize size) const = 0;
    // The calibration file's own text, which readCalibration recognises: no other format holds
    // the warp, so writeCalibration saves this.
    virtual const std::string &fileText() const = 0;
};

// A calibrated stereo camera in OpenCV's stereoCalibrate convention: X_right = R X_left + T,
// T in metres. The rectification (R1 R2 P1 P2 Q) is that of cv::stereoRectify with
// CALIB_ZERO_DISPARITY, so that after rectification a left pixel (x, y) is at (x - d, y) on the
// right. Kept in Eigen types; converted at the OpenCV boundary.
struct StereoCalibration {
    ImageSize imageSize;
    Eigen::Matrix3d K1 = Eigen::Matrix3d::Identity();
    Eigen::VectorXd D1; // OpenCV order (k1 k2 p1 p2 [k3 ...]); may be empty
    Eigen::Matrix3d K2 = Eigen::Matrix3d::Identity();
    Eigen::VectorXd D2;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d T = Eigen::Vector3d::Zero();

    Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d R2 = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix<double, 3, 4> P2 = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();

    std::string source; // the file(s) it was read from, for messages

    // Null: raw frames are rectified with K D R1 P1 (and K2 D2 R2 P2). Set: with its maps, and
    // K D R1 R2 are unused; P1 P2 Q still give the rectified geometry.
    std::shared_ptr<const RectificationWarp> warp;

    // Fills R1 R2 P1 P2 Q from K D R T with cv::stereoRectify (alpha 0, zero disparity).
    void computeRectification();

    // Of the rectified pair.
    double focalLength() const { return P1(0, 0); }                  // pixels
    Eigen::Vector2d principalPoint() const { return {P1(0, 2), P1(1, 2)}; }
    double baseline() const;                                          // metres, from P2 (or |T|)

    // Z = f B / d; +infinity for d <= 0.
    double depthOf(double disparity) const;
    // d = f B / Z; 0 for Z = +infinity.
    double disparityAt(double depth) const;
    // The 3D point (left rectified camera frame, metres) of a rectified left pixel with
    // disparity d, through Q.
    Eigen::Vector3d reproject(double x, double y, double disparity) const;

    // An error naming the calibration and both sizes when it was made for other images.
    std::expected<void, std::string> checkFits(ImageSize frames) const;
};

// What the floor's disparity needs of the rectified left camera (SPEC 4b), at a processed size:
// a downscaled map scales f and cy.
FloorGeometry floorGeometryOf(const StereoCalibration &calibration, ImageSize processed);

} // namespace stereoavoid
