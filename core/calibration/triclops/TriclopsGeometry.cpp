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

std::expected<StereoCalibration, std::string> triclopsRectifiedGeometry(const TriclopsCalibration &calibration,
                                                                        ImageSize frames)
{
    const std::string &name = calibration.source;
    if (calibration.cameraConfiguration != "2CameraHorizontal")
        return std::unexpected(name + ": the camera configuration is " + calibration.cameraConfiguration
                               + ", not a horizontal pair (2CameraHorizontal)");
    if (frames.width <= 0 || frames.height <= 0)
        return std::unexpected(name + ": no image size to scale the geometry to");
    const double fx = calibration.focalLengthX * frames.width;
    const double fy = calibration.focalLengthY * frames.height;
    // The normalisation is per axis: frames of another aspect ratio than the sensor's would get
    // pixels that are not square, which no Triclops rectification produces.
    if (std::abs(fx - fy) > 0.01 * fx)
        return std::unexpected(name + ": the geometry is for the " + std::to_string(calibration.sensorResolution.width)
                               + "x" + std::to_string(calibration.sensorResolution.height)
                               + " sensor's aspect ratio, not for " + std::to_string(frames.width) + "x"
                               + std::to_string(frames.height) + " images");
    const Eigen::Vector2d c = calibration.imageCentrePixels(frames);
    const double b = calibration.baselineMetres;

    StereoCalibration s;
    s.imageSize = frames;
    s.K1 << fx, 0.0, c.x(), 0.0, fy, c.y(), 0.0, 0.0, 1.0;
    s.K2 = s.K1;
    s.D1.resize(0);
    s.D2.resize(0);
    s.R.setIdentity();
    s.T = Eigen::Vector3d(-b, 0.0, 0.0);
    s.R1.setIdentity();
    s.R2.setIdentity();
    s.P1.setZero();
    s.P1.leftCols<3>() = s.K1;
    s.P2 = s.P1;
    s.P2(0, 3) = -fx * b;
    // OpenCV's stereoRectify Q for equal principal points: Z = f B / d.
    s.Q.setZero();
    s.Q(0, 0) = 1.0;
    s.Q(0, 3) = -c.x();
    s.Q(1, 1) = 1.0;
    s.Q(1, 3) = -c.y();
    s.Q(2, 3) = fx;
    s.Q(3, 2) = 1.0 / b;
    s.source = name + " (for depth and T in metres of already-rectified Triclops images)";
    return s;
}

} // namespace stereoavoid
