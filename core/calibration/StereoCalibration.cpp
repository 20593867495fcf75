#include "core/calibration/StereoCalibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

namespace stereoavoid {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

cv::Mat toMat(const Eigen::VectorXd &v)
{
    cv::Mat m;
    if (v.size() > 0)
        cv::eigen2cv(v, m);
    return m;
}

bool inside(const Eigen::Vector2d &p, ImageSize frames)
{
    return p.x() >= 0.0 && p.y() >= 0.0 && p.x() < frames.width && p.y() < frames.height;
}

std::string pointText(const Eigen::Vector2d &p)
{
    char text[64];
    std::snprintf(text, sizeof text, "(%.1f, %.1f)", p.x(), p.y());
    return text;
}

} // namespace

void StereoCalibration::computeRectification()
{
    // stereoRectify needs the image size to place the new principal points and to fit alpha 0;
    // without one there is nothing sensible to compute (the reader reports it before calling).
    if (imageSize.width <= 0 || imageSize.height <= 0)
        return;

    cv::Mat k1, k2, r, t;
    cv::eigen2cv(K1, k1);
    cv::eigen2cv(K2, k2);
    cv::eigen2cv(R, r);
    cv::eigen2cv(T, t);
    cv::Mat r1, r2, p1, p2, q;
    // Throws cv::Exception on inconsistent input; callers that read files catch it.
    cv::stereoRectify(k1, toMat(D1), k2, toMat(D2), cv::Size(imageSize.width, imageSize.height), r, t,
                      r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, 0.0);
    cv::cv2eigen(r1, R1);
    cv::cv2eigen(r2, R2);
    cv::cv2eigen(p1, P1);
    cv::cv2eigen(p2, P2);
    cv::cv2eigen(q, Q);
}

double StereoCalibration::baseline() const
{
    if (P2(0, 0) != 0.0)
        return -P2(0, 3) / P2(0, 0);
    return T.norm(); // not rectified yet: the distance between the optical centres
}

double StereoCalibration::depthOf(double disparity) const
{
    // An invalid disparity stays invalid: reading it as "infinitely far" would call it free space.
    if (std::isnan(disparity))
        return kNaN;
    if (disparity <= 0.0)
        return kInfinity;
    return focalLength() * baseline() / disparity;
}

double StereoCalibration::disparityAt(double depth) const
{
    if (std::isnan(depth) || depth <= 0.0)
        return kNaN; // on or behind the camera: no disparity exists
    if (std::isinf(depth))
        return 0.0;
    return focalLength() * baseline() / depth;
}

Eigen::Vector3d StereoCalibration::reproject(double x, double y, double disparity) const
{
    const Eigen::Vector4d h = Q * Eigen::Vector4d(x, y, disparity, 1.0);
    return h.head<3>() / h(3);
}

std::expected<void, std::string> StereoCalibration::checkFits(ImageSize frames) const
{
    const std::string name = source.empty() ? std::string("calibration") : source;
    if (frames.width <= 0 || frames.height <= 0)
        return std::unexpected(name + ": the frames have no size (" + sizeText(frames) + ")");

    if (imageSize.width > 0 && imageSize.height > 0) {
        if (imageSize == frames)
            return {};
        return std::unexpected(name + ": calibration is for " + sizeText(imageSize) + " images, the frames are "
                               + sizeText(frames));
    }

    // The size is unknown: accept any frames the camera could have made, i.e. those that hold
    // the principal point (raw, and rectified when computed).
    const Eigen::Vector2d raw(K1(0, 2), K1(1, 2));
    if (!inside(raw, frames))
        return std::unexpected(name + ": calibration has no image size and its principal point " + pointText(raw)
                               + " lies outside the " + sizeText(frames) + " frames");
    if (P1(0, 0) != 0.0 && !inside(principalPoint(), frames))
        return std::unexpected(name + ": calibration has no image size and its rectified principal point "
                               + pointText(principalPoint()) + " lies outside the " + sizeText(frames) + " frames");
    return {};
}

FloorGeometry floorGeometryOf(const StereoCalibration &calibration, ImageSize processed)
{
    const double scale = calibration.imageSize.height > 0 && processed.height > 0
        ? double(processed.height) / calibration.imageSize.height
        : 1.0;
    // Pixel centres sit at whole coordinates, so a row scales about -0.5.
    return FloorGeometry{calibration.focalLength() * scale, calibration.baseline(),
                         (calibration.principalPoint().y() + 0.5) * scale - 0.5};
}

} // namespace stereoavoid
