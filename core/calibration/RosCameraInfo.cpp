#include "core/calibration/RosCameraInfo.h"

#include <Eigen/LU>

#include <cmath>
#include <filesystem>
#include <utility>

namespace stereoavoid::calibration_detail {

namespace fsys = std::filesystem;

namespace {

struct RosCamera {
    ImageSize size;
    Eigen::Matrix3d K;
    Eigen::VectorXd D;
    Eigen::Matrix3d R;
    Eigen::Matrix<double, 3, 4> P;
};

Expected<RosCamera> readRosCamera(const std::string &file)
{
    auto storage = openStorage(file);
    if (!storage)
        return std::unexpected(storage.error());
    const cv::FileNode root = storage->root();
    if (!isRosCameraInfo(root))
        return fail(file, "not a ROS camera_info file (no camera_matrix and projection_matrix)");

    RosCamera cam;
    auto size = imageSizeIn(root, file);
    if (!size)
        return std::unexpected(size.error());
    cam.size = *size;
    auto k = fixedMatrix<3, 3>(root, file, "camera_matrix");
    if (!k)
        return std::unexpected(k.error());
    if (auto check = checkCameraMatrix(*k, file, "camera_matrix"); !check)
        return std::unexpected(check.error());
    cam.K = *k;

    // plumb_bob and rational_polynomial are OpenCV's own order; equidistant is the fisheye model,
    // which the pinhole rectification here cannot use.
    const cv::FileNode modelNode = child(root, "distortion_model");
    const std::string model = modelNode.isString() ? static_cast<std::string>(modelNode) : std::string();
    if (!model.empty() && model != "plumb_bob" && model != "rational_polynomial")
        return fail(file, "distortion model '" + model + "' is not supported (plumb_bob or rational_polynomial)");
    if (has(root, "distortion_coefficients")) {
        auto d = distortion(root, file, "distortion_coefficients");
        if (!d)
            return std::unexpected(d.error());
        cam.D = *d;
    }

    auto r = fixedMatrix<3, 3>(root, file, "rectification_matrix");
    if (!r)
        return std::unexpected(r.error());
    if (auto check = checkRotation(*r, file, "rectification_matrix"); !check)
        return std::unexpected(check.error());
    cam.R = *r;
    auto p = fixedMatrix<3, 4>(root, file, "projection_matrix");
    if (!p)
        return std::unexpected(p.error());
    if (!((*p)(0, 0) > 0.0) || std::abs(p->leftCols<3>().determinant()) < 1e-12)
        return fail(file, "'projection_matrix' is not a camera projection");
    cam.P = *p;
    return cam;
}

} // namespace

bool isRosCameraInfo(const cv::FileNode &root)
{
    return has(root, "camera_matrix") && has(root, "projection_matrix");
}

Expected<StereoCalibration> readRosCameraInfo(const std::string &leftFile, const std::string &rightFile,
                                              const std::string &named)
{
    std::error_code ec;
    for (const auto &[file, other] : {std::pair{leftFile, rightFile}, std::pair{rightFile, leftFile}}) {
        if (!fsys::is_regular_file(file, ec))
            return fail(other, fileName(file) + " not found beside it");
    }
    auto left = readRosCamera(leftFile);
    if (!left)
        return std::unexpected(left.error());
    auto right = readRosCamera(rightFile);
    if (!right)
        return std::unexpected(right.error());

    StereoCalibration c;
    c.source = besideName(named, named == leftFile ? rightFile : leftFile);
    if (!(left->size == right->size))
        return fail(c.source, "left images are " + sizeText(left->size.width, left->size.height) + ", right ones "
                                  + sizeText(right->size.width, right->size.height));
    const double tx = right->P(0, 3) / right->P(0, 0);
    if (tx == 0.0)
        return fail(rightFile, "projection_matrix has no baseline (P[0][3] = 0): not the right camera of a "
                               "rectified stereo pair");
    c.imageSize = left->size;
    c.K1 = left->K;
    c.D1 = left->D;
    c.K2 = right->K;
    c.D2 = right->D;
    c.R1 = left->R;
    c.R2 = right->R;
    c.P1 = left->P;
    c.P2 = right->P;

    // Rectified frames: X_rl = R1 X_left, X_rr = R2 X_right, and P2 = K' [I | t] with the right
    // rectified camera displaced by t = K'^-1 P2.col(3) (= (-B, 0, 0) for a horizontal pair), so
    // X_rr = X_rl + t. Hence X_right = R2^T R1 X_left + R2^T t.
    const Eigen::Vector3d t = right->P.leftCols<3>().inverse() * right->P.col(3);
    c.R = c.R2.transpose() * c.R1;
    c.T = c.R2.transpose() * t;
    c.Q = disparityToDepth(c.P1, c.P2);
    return c;
}

Expected<StereoCalibration> readRosCameraInfoPair(const std::string &named)
{
    const fsys::path path(named);
    for (const auto &[from, to] : {std::pair{"left", "right"}, std::pair{"Left", "Right"},
                                   std::pair{"right", "left"}, std::pair{"Right", "Left"}}) {
        const std::string other = sibling(path, from, to);
        if (other.empty())
            continue;
        const bool namedIsLeft = std::string(from) == "left" || std::string(from) == "Left";
        return namedIsLeft ? readRosCameraInfo(named, other, named) : readRosCameraInfo(other, named, named);
    }
    return fail(named, "a ROS camera_info file whose name says neither left nor right: name the pair "
                       "left.yaml and right.yaml");
}

} // namespace stereoavoid::calibration_detail
