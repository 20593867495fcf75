#include "core/Rectifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace stereoavoid {

namespace {

std::string sizeText(const cv::Mat &m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

cv::Mat toCv(const auto &eigen)
{
    cv::Mat m;
    cv::eigen2cv(eigen, m);
    return m;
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
        return std::unexpected("left is " + sizeText(rawLeft) + " and right is " + sizeText(rawRight)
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
        const cv::Mat d1 = c.D1.size() ? toCv(c.D1) : cv::Mat();
        const cv::Mat d2 = c.D2.size() ? toCv(c.D2) : cv::Mat();
        cv::initUndistortRectifyMap(toCv(c.K1), d1, toCv(c.R1), toCv(c.P1), rawLeft.size(), CV_16SC2, m_leftMap1,
                                    m_leftMap2);
        cv::initUndistortRectifyMap(toCv(c.K2), d2, toCv(c.R2), toCv(c.P2), rawLeft.size(), CV_16SC2, m_rightMap1,
                                    m_rightMap2);
        m_mapSize = rawLeft.size();
    }
    cv::remap(rawLeft, left, m_leftMap1, m_leftMap2, cv::INTER_LINEAR);
    cv::remap(rawRight, right, m_rightMap1, m_rightMap2, cv::INTER_LINEAR);
    return {};
}

} // namespace stereoavoid
