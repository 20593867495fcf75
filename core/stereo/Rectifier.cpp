#include "core/stereo/Rectifier.h"

#include "core/base/SizeText.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace stereoavoid {

namespace {

cv::Mat toCv(const auto &eigen)
{
    cv::Mat m;
    cv::eigen2cv(eigen, m);
    return m;
}

// The warp's float maps of one camera at the raw size, whose values are raw positions.
std::expected<std::pair<cv::Mat, cv::Mat>, std::string> warpMaps(const RectificationWarp &warp,
                                                                  RectificationWarp::Camera camera, cv::Size size)
{
    auto maps = warp.maps(camera, ImageSize{size.width, size.height});
    if (!maps)
        return std::unexpected(maps.error());
    const std::size_t pixels = std::size_t(size.width) * std::size_t(size.height);
    if (!(maps->size == ImageSize{size.width, size.height}) || maps->x.size() != pixels || maps->y.size() != pixels)
        return std::unexpected("the rectification warp gave maps of another size than the " + std::to_string(size.width)
                               + "x" + std::to_string(size.height) + " frames");
    return std::pair{cv::Mat(size, CV_32FC1, maps->x.data()).clone(), cv::Mat(size, CV_32FC1, maps->y.data()).clone()};
}

// Float maps in initUndistortRectifyMap's fixed-point form, which remaps about twice as fast. At a
// processed size the maps are reduced first: INTER_AREA takes a block's mean raw position, which is
// the raw position of the processed pixel's centre.
std::shared_ptr<const RemapMaps> fixedPoint(const cv::Mat &x, const cv::Mat &y, cv::Size size)
{
    auto maps = std::make_shared<RemapMaps>();
    if (x.size() == size) {
        cv::convertMaps(x, y, maps->positions, maps->fractions, CV_16SC2);
    } else {
        cv::Mat sx, sy;
        cv::resize(x, sx, size, 0, 0, cv::INTER_AREA);
        cv::resize(y, sy, size, 0, 0, cv::INTER_AREA);
        cv::convertMaps(sx, sy, maps->positions, maps->fractions, CV_16SC2);
    }
    return maps;
}

// The pinhole model's maps: raw camera K D R, the rectified projection at the output size.
std::shared_ptr<const RemapMaps> pinholeMaps(const Eigen::Matrix3d &k, const Eigen::VectorXd &d,
                                             const Eigen::Matrix3d &r, const Eigen::Matrix<double, 3, 4> &p,
                                             cv::Size size)
{
    auto maps = std::make_shared<RemapMaps>();
    cv::initUndistortRectifyMap(toCv(k), d.size() ? toCv(d) : cv::Mat(), toCv(r), toCv(p), size, CV_16SC2,
                                maps->positions, maps->fractions);
    return maps;
}

} // namespace

StereoCalibration scaledCalibration(const StereoCalibration &calibration, ImageSize from, ImageSize to)
{
    StereoCalibration s = calibration;
    s.imageSize = to;
    if (from.width <= 0 || from.height <= 0 || from == to)
        return s;
    const double sx = double(to.width) / from.width, sy = double(to.height) / from.height;
    // x' = sx x + (sx - 1) / 2: pixel centres map onto pixel centres.
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
    a(0, 0) = sx;
    a(1, 1) = sy;
    a(0, 2) = 0.5 * (sx - 1.0);
    a(1, 2) = 0.5 * (sy - 1.0);
    s.K1 = a * calibration.K1;
    s.K2 = a * calibration.K2;
    s.P1 = a * calibration.P1;
    s.P2 = a * calibration.P2;
    // Q takes (x', y', d', 1): back to the old pixels, then scaled so that Q(2, 3) is the new focal length.
    Eigen::Matrix4d back = Eigen::Matrix4d::Identity();
    back(0, 0) = 1.0 / sx;
    back(1, 1) = 1.0 / sy;
    back(2, 2) = 1.0 / sx;
    back(0, 3) = -a(0, 2) / sx;
    back(1, 3) = -a(1, 2) / sy;
    s.Q = sx * calibration.Q * back;
    return s;
}

ImageSize processedSize(ImageSize camera, int downscale)
{
    if (downscale <= 1)
        return camera;
    return {(camera.width + downscale / 2) / downscale, (camera.height + downscale / 2) / downscale};
}

double disparityAtDownscale(const StereoCalibration &camera, double metres, int downscale)
{
    return camera.disparityAt(metres) / downscale;
}

double depthAtDownscale(const StereoCalibration &camera, double disparity, int downscale)
{
    return camera.depthOf(disparity * downscale);
}

std::expected<void, std::string> checkDownscale(int downscale)
{
    if (downscale == 1 || downscale == 2 || downscale == 4)
        return {};
    return std::unexpected("--downscale: " + std::to_string(downscale) + " is not a downscale factor; allowed: 1, 2 or 4");
}

cv::Mat RectifiedView::image() const
{
    if (!m_maps || m_source.empty())
        return m_source;
    cv::Mat out;
    cv::remap(m_source, out, m_maps->positions, m_maps->fractions, cv::INTER_LINEAR);
    return out;
}

void Rectifier::setCalibration(std::optional<StereoCalibration> calibration)
{
    m_calibration = std::move(calibration);
    m_mapSize = {}; // maps are rebuilt on the next frame
}

std::expected<void, std::string> Rectifier::setDownscale(int downscale)
{
    if (auto allowed = checkDownscale(downscale); !allowed)
        return allowed;
    if (downscale != m_downscale)
        m_mapSize = {};
    m_downscale = downscale;
    return {};
}

std::expected<void, std::string> Rectifier::buildMaps(cv::Size raw)
{
    m_left.reset();
    m_right.reset();
    m_viewLeft.reset();
    m_processedCalibration.reset();
    const ImageSize rawSize{raw.width, raw.height};
    const ImageSize processed = processedSize(rawSize, m_downscale);
    const cv::Size out(processed.width, processed.height);
    if (!m_calibration) {
        m_mapSize = raw;
        return {};
    }
    const StereoCalibration &c = *m_calibration;
    const StereoCalibration atProcessed = scaledCalibration(c, rawSize, processed);
    if (c.warp) {
        auto left = warpMaps(*c.warp, RectificationWarp::Camera::Left, raw);
        if (!left)
            return std::unexpected(left.error());
        auto right = warpMaps(*c.warp, RectificationWarp::Camera::Right, raw);
        if (!right)
            return std::unexpected(right.error());
        m_left = fixedPoint(left->first, left->second, out);
        m_right = fixedPoint(right->first, right->second, out);
        m_viewLeft = out == raw ? m_left : fixedPoint(left->first, left->second, raw);
    } else {
        m_left = pinholeMaps(c.K1, c.D1, c.R1, atProcessed.P1, out);
        m_right = pinholeMaps(c.K2, c.D2, c.R2, atProcessed.P2, out);
        m_viewLeft = out == raw ? m_left : pinholeMaps(c.K1, c.D1, c.R1, c.P1, raw);
    }
    m_processedCalibration = atProcessed;
    m_mapSize = raw;
    return {};
}

std::expected<void, std::string> Rectifier::rectify(const cv::Mat &rawLeft, const cv::Mat &rawRight, cv::Mat &left,
                                                    cv::Mat &right)
{
    if (rawLeft.size() != rawRight.size())
        return std::unexpected("left is " + sizeText(rawLeft.size()) + " and right is " + sizeText(rawRight.size())
                               + "; a stereo pair has one size");
    if (m_calibration) {
        if (auto fits = m_calibration->checkFits(ImageSize{rawLeft.cols, rawLeft.rows}); !fits)
            return fits;
    }
    if (m_mapSize != rawLeft.size()) {
        if (auto built = buildMaps(rawLeft.size()); !built)
            return built;
    }
    if (!m_calibration) {
        if (m_downscale == 1) {
            left = rawLeft;
            right = rawRight;
        } else {
            const ImageSize out = processedSize({rawLeft.cols, rawLeft.rows}, m_downscale);
            cv::resize(rawLeft, left, cv::Size(out.width, out.height), 0, 0, cv::INTER_AREA);
            cv::resize(rawRight, right, cv::Size(out.width, out.height), 0, 0, cv::INTER_AREA);
        }
        return {};
    }
    cv::remap(rawLeft, left, m_left->positions, m_left->fractions, cv::INTER_LINEAR);
    cv::remap(rawRight, right, m_right->positions, m_right->fractions, cv::INTER_LINEAR);
    return {};
}

RectifiedView Rectifier::viewOf(const cv::Mat &rawLeft) const
{
    return RectifiedView(rawLeft, m_viewLeft);
}

} // namespace stereoavoid
