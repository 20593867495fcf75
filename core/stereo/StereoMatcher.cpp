#include "core/stereo/StereoMatcher.h"

#include "core/base/GreyImage.h"
#include "core/stereo/StereoPairCheck.h"

#include <limits>

namespace stereoavoid {

namespace {

int toOpenCv(SemiGlobalMode mode)
{
    switch (mode) {
    case SemiGlobalMode::Sgbm: return cv::StereoSGBM::MODE_SGBM;
    case SemiGlobalMode::FullDp: return cv::StereoSGBM::MODE_HH;
    case SemiGlobalMode::Sgbm3Way: return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SemiGlobalMode::Hh4: return cv::StereoSGBM::MODE_HH4;
    }
    return cv::StereoSGBM::MODE_SGBM;
}

// OpenCV's fixed point (1/16 px, below min disparity = unmatched) to pixels with NaN. A plain
// vectorised loop: a fraction of a millisecond at 640x480, beside the matcher's own cost.
void toPixels(const cv::Mat &fixedPoint, int minDisparity, DisparityMap &map)
{
    const short firstValid = static_cast<short>(minDisparity * int(cv::StereoMatcher::DISP_SCALE));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float scale = 1.0f / static_cast<float>(int(cv::StereoMatcher::DISP_SCALE));
    const int blind = map.blindColumns;
    const int width = fixedPoint.cols;
    for (int y = 0; y < fixedPoint.rows; ++y) {
        const short *in = fixedPoint.ptr<short>(y);
        float *out = map.pixels.ptr<float>(y);
        for (int x = 0; x < blind; ++x)
            out[x] = nan; // nothing was searched here, whatever the matcher wrote
#pragma omp simd
        for (int x = blind; x < width; ++x)
            out[x] = in[x] < firstValid ? nan : static_cast<float>(in[x]) * scale;
    }
}

} // namespace

StereoMatcher::StereoMatcher(const MatcherParameters &parameters)
    : m_bm(cv::StereoBM::create())
    , m_sgbm(cv::StereoSGBM::create())
{
    if (!setParameters(parameters))
        setParameters(MatcherParameters{}); // invalid construction values fall back to the defaults
}

std::expected<void, std::string> StereoMatcher::setParameters(const MatcherParameters &parameters)
{
    if (auto valid = parameters.validate(); !valid)
        return valid;
    if (parameters.kind == MatcherKind::Sad) {
        if (auto valid = m_sad.setParameters(parameters); !valid)
            return valid;
    }
    m_parameters = parameters;
    applyToOpenCv(m_sgbmChannels > 0 ? m_sgbmChannels : 1);
    return {};
}

void StereoMatcher::applyToOpenCv(int channels)
{
    const MatcherParameters &p = m_parameters;
    m_bm->setMinDisparity(p.range.minDisparity);
    m_bm->setNumDisparities(p.range.numDisparities);
    m_bm->setBlockSize(std::max(p.blockSize, 5));
    m_bm->setPreFilterType(p.preFilterType == PreFilter::XSobel ? cv::StereoBM::PREFILTER_XSOBEL
                                                                : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
    m_bm->setPreFilterSize(p.preFilterSize);
    m_bm->setPreFilterCap(p.preFilterCap);
    m_bm->setTextureThreshold(p.textureThreshold);
    m_bm->setUniquenessRatio(p.uniquenessRatio);
    m_bm->setSpeckleWindowSize(p.speckleWindowSize);
    m_bm->setSpeckleRange(16 * p.speckleRange); // StereoBM reads 1/16 px; ours is pixels for every matcher
    m_bm->setDisp12MaxDiff(p.disp12MaxDiff);

    m_sgbmChannels = channels;
    m_sgbm->setMinDisparity(p.range.minDisparity);
    m_sgbm->setNumDisparities(p.range.numDisparities);
    m_sgbm->setBlockSize(p.blockSize);
    m_sgbm->setPreFilterCap(p.preFilterCap);
    m_sgbm->setUniquenessRatio(p.uniquenessRatio);
    m_sgbm->setSpeckleWindowSize(p.speckleWindowSize);
    m_sgbm->setSpeckleRange(p.speckleRange); // StereoSGBM multiplies by 16 itself
    m_sgbm->setDisp12MaxDiff(p.disp12MaxDiff);
    m_sgbm->setP1(p.effectiveP1(channels));
    m_sgbm->setP2(p.effectiveP2(channels));
    m_sgbm->setMode(toOpenCv(p.mode));
}

std::expected<DisparityMap, std::string> StereoMatcher::compute(const cv::Mat &left, const cv::Mat &right)
{
    if (auto valid = checkStereoPair(left, right, m_parameters.blockSize); !valid)
        return std::unexpected(valid.error());

    if (m_parameters.kind == MatcherKind::Sad) {
        auto map = m_sad.compute(left, right);
        m_fixedPoint = m_sad.fixedPointDisparity();
        return map;
    }

    try {
        if (m_parameters.kind == MatcherKind::BlockMatching) {
            m_bm->compute(asGrey(left, m_greyLeft), asGrey(right, m_greyRight), m_fixedPoint);
        } else {
            if (left.channels() != m_sgbmChannels)
                applyToOpenCv(left.channels());
            m_sgbm->compute(left, right, m_fixedPoint);
        }
    } catch (const cv::Exception &e) {
        return std::unexpected("stereo matching failed: " + e.msg);
    }

    DisparityMap map;
    map.blindColumns = m_parameters.range.blindColumns(left.cols);
    map.pixels.create(m_fixedPoint.rows, m_fixedPoint.cols);
    toPixels(m_fixedPoint, m_parameters.range.minDisparity, map);
    return map;
}

} // namespace stereoavoid
