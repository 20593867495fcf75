#include "core/calibration/BoofCvCalibration.h"

#include <array>
#include <utility>

namespace stereoavoid::calibration_detail {

namespace {

struct BoofCamera {
    ImageSize size;
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    Eigen::VectorXd D;
};

Expected<BoofCamera> readBoofCamera(const cv::FileNode &root, const std::string &file, const std::string &side)
{
    const cv::FileNode node = child(root, side.c_str());
    const cv::FileNode pinhole = child(node, "pinhole");
    if (!pinhole.isMap())
        return fail(file, "'" + side + "' has no 'pinhole' parameters");
    // BoofCV writes the model and, for pinhole_radial_tangential, every distortion term: one that
    // is missing means a file cut short, not a camera without distortion.
    const cv::FileNode modelNode = child(node, "model");
    const std::string model = modelNode.isString() ? static_cast<std::string>(modelNode) : std::string();
    if (model.empty())
        return fail(file, "'" + side + ".model' is missing (pinhole_radial_tangential or pinhole)");
    if (model != "pinhole_radial_tangential" && model != "pinhole")
        return fail(file, "'" + side + "' camera model '" + model + "' is not supported (pinhole_radial_tangential)");
    if (model == "pinhole_radial_tangential") {
        const cv::FileNode terms = child(node, "radial_tangential");
        for (const char *key : {"radial", "t1", "t2"}) {
            if (!has(terms, key))
                return fail(file, "'" + side + ".radial_tangential." + key + "' is missing");
        }
    }

    BoofCamera cam;
    const std::string prefix = side + ".pinhole.";
    std::array<double, 4> f{};
    const std::array<const char *, 4> keys{"fx", "fy", "cx", "cy"};
    for (std::size_t i = 0; i < keys.size(); ++i) {
        auto v = number(child(pinhole, keys[i]), file, prefix + keys[i]);
        if (!v)
            return std::unexpected(v.error());
        f[i] = *v;
    }
    double skew = 0.0;
    if (has(pinhole, "skew")) {
        auto v = number(child(pinhole, "skew"), file, prefix + "skew");
        if (!v)
            return std::unexpected(v.error());
        skew = *v;
    }
    auto w = integer(child(pinhole, "width"), file, prefix + "width", 1, kLargestImageSide);
    if (!w)
        return std::unexpected(w.error());
    auto h = integer(child(pinhole, "height"), file, prefix + "height", 1, kLargestImageSide);
    if (!h)
        return std::unexpected(h.error());
    if (*w <= 0 || *h <= 0)
        return fail(file, "'" + side + "' image size " + sizeText(*w, *h) + " is not valid");
    cam.size = {*w, *h};
    cam.K << f[0], skew, f[2], 0.0, f[1], f[3], 0.0, 0.0, 1.0;
    if (auto check = checkCameraMatrix(cam.K, file, side + ".pinhole"); !check)
        return std::unexpected(check.error());

    // BoofCV: radial k1 k2 [k3] as OpenCV's; tangential t1 t2 enter x and y exactly as OpenCV's
    // p1 p2 (x += 2 t1 x y + t2 (r^2 + 2 x^2)). OpenCV order: k1 k2 p1 p2 [k3].
    std::array<double, 3> k{};
    double t1 = 0.0, t2 = 0.0;
    std::size_t radialCount = 0;
    const cv::FileNode rt = child(node, "radial_tangential");
    if (!rt.empty()) {
        const cv::FileNode radial = child(rt, "radial");
        if (!radial.empty()) {
            if (!radial.isSeq() || radial.size() > 3)
                return fail(file, "'" + side + ".radial_tangential.radial' must hold at most 3 coefficients");
            radialCount = radial.size();
            for (std::size_t i = 0; i < radialCount; ++i) {
                auto v = number(radial[static_cast<int>(i)], file, side + ".radial_tangential.radial");
                if (!v)
                    return std::unexpected(v.error());
                k[i] = *v;
            }
        }
        for (auto &[key, value] : {std::pair{"t1", &t1}, std::pair{"t2", &t2}}) {
            if (!has(rt, key))
                continue;
            auto v = number(child(rt, key), file, side + ".radial_tangential." + key);
            if (!v)
                return std::unexpected(v.error());
            *value = *v;
        }
    }
    cam.D = radialCount == 3 ? Eigen::VectorXd(5) : Eigen::VectorXd(4);
    cam.D.head<4>() << k[0], k[1], t1, t2;
    if (radialCount == 3)
        cam.D(4) = k[2];
    return cam;
}

} // namespace

bool isBoofCvCalibration(const cv::FileNode &root)
{
    return has(root, "rightToLeft") && has(root, "left");
}

Expected<StereoCalibration> readBoofCvCalibration(const std::string &file, const cv::FileNode &root)
{
    auto left = readBoofCamera(root, file, "left");
    if (!left)
        return std::unexpected(left.error());
    auto right = readBoofCamera(root, file, "right");
    if (!right)
        return std::unexpected(right.error());
    if (!(left->size == right->size))
        return fail(file, "left images are " + sizeText(left->size.width, left->size.height) + ", right ones "
                              + sizeText(right->size.width, right->size.height));

    const cv::FileNode rightToLeft = child(root, "rightToLeft");
    const cv::FileNode rotation = child(rightToLeft, "rotation");
    if (!rotation.isSeq() || rotation.size() != 9)
        return fail(file, "'rightToLeft.rotation' must hold 9 values (3x3, row-major)");
    Eigen::Matrix3d r;
    for (int i = 0; i < 9; ++i) {
        auto v = number(rotation[i], file, "rightToLeft.rotation");
        if (!v)
            return std::unexpected(v.error());
        r(i / 3, i % 3) = *v;
    }
    if (auto check = checkRotation(r, file, "rightToLeft.rotation"); !check)
        return std::unexpected(check.error());
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
        const char *key = i == 0 ? "x" : i == 1 ? "y" : "z";
        auto v = number(child(rightToLeft, key), file, std::string("rightToLeft.") + key);
        if (!v)
            return std::unexpected(v.error());
        t(i) = *v;
    }

    StereoCalibration c;
    c.source = file;
    c.imageSize = left->size;
    c.K1 = left->K;
    c.D1 = left->D;
    c.K2 = right->K;
    c.D2 = right->D;
    // BoofCV: X_left = R X_right + t (millimetres). OpenCV: X_right = R^T X_left - R^T t.
    c.R = r.transpose();
    c.T = -r.transpose() * t / 1000.0;
    c.computeRectification();
    return c;
}

} // namespace stereoavoid::calibration_detail
