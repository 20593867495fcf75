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

// The warp's float maps in the same fixed-point form as initUndistortRectifyMap's CV_16SC2, which
// remaps about twice as fast as float maps.
std::expected<void, std::string> warpMaps(const RectificationWarp &warp, RectificationWarp::Camera camera,
                                          cv::Size size, cv::Mat &map1, cv::Mat &map2)
{
    auto maps = warp.maps(camera, ImageSize{size.width, size.height});
    if (!maps)
        return std::unexpected(maps.error());
    const std::size_t pixels = std::size_t(size.width) * std::size_t(size.height);
    if (!(maps->size == ImageSize{size.width, size.height}) || maps->x.size() != pixels || maps->y.size() != pixels)
        return std::unexpected("the rectification warp gave maps of another size than the " + std::to_string(size.width)
                               + "x" + std::to_string(size.height) + " frames");
    const cv::Mat x(size, CV_32FC1, maps->x.data());
    const cv::Mat y(size, CV_32FC1, maps->y.data());
    cv::convertMaps(x, y, map1, map2, CV_16SC2);
    return {};
}

} // namespace

void Rectifier::setCalibration(std::optional<StereoCalibration> calibration)
{
    m_calibration = std::move(calibration);
    m_mapSize = {}; // maps are rebuilt on the next frame
}

std::expected<void, std::string> Rectifier::rectify(const cv::Mat &rawLeft, const cv::Mat &rawRight, cv::Mat &left,
                                                    cv::Mat &right)
{
    if (rawLeft.size() != rawRight.size())
        return std::unexpected("left is " + sizeText(rawLeft.size()) + " and right is " + sizeText(rawRight.size())
                               + "; a stereo pair has one size");
    if (!m_calibration) {
        left = rawLeft;
        right = rawRight;
        return {};
    }
    if (auto fits = m_calibration->checkFits(ImageSize{rawLeft.cols, rawLeft.rows}); !fits)
        return fits;

    if (m_mapSize != rawLeft.size()) {
        const StereoCalibration &c = *m_calibration;
        if (c.warp) {
            if (auto made = warpMaps(*c.warp, RectificationWarp::Camera::Left, rawLeft.size(), m_leftMap1, m_leftMap2);
                !made)
                return made;
            if (auto made = warpMaps(*c.warp, RectificationWarp::Camera::Right, rawLeft.size(), m_rightMap1, m_rightMap2);
                !made)
                return made;
        } else {
            const cv::Mat d1 = c.D1.size() ? toCv(c.D1) : cv::Mat();
            const cv::Mat d2 = c.D2.size() ? toCv(c.D2) : cv::Mat();
            cv::initUndistortRectifyMap(toCv(c.K1), d1, toCv(c.R1), toCv(c.P1), rawLeft.size(), CV_16SC2, m_leftMap1,
                                        m_leftMap2);
            cv::initUndistortRectifyMap(toCv(c.K2), d2, toCv(c.R2), toCv(c.P2), rawLeft.size(), CV_16SC2, m_rightMap1,
                                        m_rightMap2);
        }
        m_mapSize = rawLeft.size();
    }
    cv::remap(rawLeft, left, m_leftMap1, m_leftMap2, cv::INTER_LINEAR);
    cv::remap(rawRight, right, m_rightMap1, m_rightMap2, cv::INTER_LINEAR);
    return {};
}

} // namespace stereoavoid
