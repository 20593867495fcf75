#pragma once

#include "core/calibration/StereoCalibration.h"

#include <opencv2/core.hpp>

#include <expected>
#include <memory>
#include <optional>
#include <string>

namespace stereoavoid {

// The same camera with images of another size: K, P and Q scale with the image (pixel centres
// sit at whole coordinates, so positions scale about -0.5). `from` is the size the calibration's
// pixels are for (its imageSize, or the frames' when it has none).
StereoCalibration scaledCalibration(const StereoCalibration &calibration, ImageSize from, ImageSize to);

// The size a frame of the camera's size is processed at: each side divided by the factor, rounded.
ImageSize processedSize(ImageSize camera, int downscale);

// A distance as a disparity in pixels at 1/downscale of the camera's resolution, where the focal
// length is the camera's / downscale, and a disparity there back to a distance: for T in metres.
double disparityAtDownscale(const StereoCalibration &camera, double metres, int downscale);
double depthAtDownscale(const StereoCalibration &camera, double disparity, int downscale);

// The allowed downscale factors, and the message naming --downscale for any other.
std::expected<void, std::string> checkDownscale(int downscale);

// Fixed-point maps for cv::remap (CV_16SC2 positions and CV_16UC1 fractions), immutable once
// built so that frames on other threads can share them.
struct RemapMaps {
    cv::Mat positions;
    cv::Mat fractions;
};

// The full-size rectified left image for a view, made only when asked for: it holds the raw image
// (shared, not copied) and the full-size maps, so a window pays one remap per frame it shows and a
// headless run pays none.
class RectifiedView
{
public:
    RectifiedView() = default;
    // `maps` null: `source` is shown as it is (already rectified, or uncalibrated).
    RectifiedView(cv::Mat source, std::shared_ptr<const RemapMaps> maps)
        : m_source(std::move(source))
        , m_maps(std::move(maps))
    {
    }

    bool empty() const { return m_source.empty(); }
    // Colour when the camera's image is; a new image on every call.
    cv::Mat image() const;

private:
    cv::Mat m_source;
    std::shared_ptr<const RemapMaps> m_maps;
};

// Removes lens distortion and makes epipolar lines horizontal, with the pinhole model (K D R P)
// or, when the calibration has one, its own warp (Point Grey's B-splines), straight to the
// processed size: the maps sample the raw image at the processed pixels' centres, so rectifying
// and downscaling are one remap. The fixed-point maps are computed once per calibration, image size
// and factor. Without a calibration, pairs are taken to be rectified already: passed through at
// factor 1, else reduced with INTER_AREA.
class Rectifier
{
public:
    void setCalibration(std::optional<StereoCalibration> calibration);
    const std::optional<StereoCalibration> &calibration() const { return m_calibration; }
    // 1, 2 or 4; on error the factor stays.
    std::expected<void, std::string> setDownscale(int downscale);
    int downscale() const { return m_downscale; }
    // The calibration at the processed size of the last frame (focal length, principal point and
    // Q in processed pixels), when calibrated.
    const std::optional<StereoCalibration> &processedCalibration() const { return m_processedCalibration; }

    // Errors: sizes differ, the calibration is for other images, or its warp cannot make maps. The
    // outputs are new images at the processed size, or the inputs themselves when nothing is to
    // be done (uncalibrated at factor 1).
    std::expected<void, std::string> rectify(const cv::Mat &rawLeft, const cv::Mat &rawRight, cv::Mat &left,
                                             cv::Mat &right);

    // The full-size view of the raw left image of the last rectified pair.
    RectifiedView viewOf(const cv::Mat &rawLeft) const;

private:
    std::expected<void, std::string> buildMaps(cv::Size raw);

    std::optional<StereoCalibration> m_calibration;
    std::optional<StereoCalibration> m_processedCalibration;
    int m_downscale = 1;
    cv::Size m_mapSize; // the raw size the maps are for; empty: to be built
    std::shared_ptr<const RemapMaps> m_left, m_right;
    std::shared_ptr<const RemapMaps> m_viewLeft; // full size; the same as m_left at factor 1
};

} // namespace stereoavoid
