#pragma once

// The baseline every benchmark compares against: a bare cv::StereoBM set exactly as
// StereoMatcher sets it from the same parameters.
#include "core/stereo/StereoMatcher.h"

#include <opencv2/calib3d.hpp>

namespace stereoavoid {

inline cv::Ptr<cv::StereoBM> makeBareStereoBM(const MatcherParameters &p)
{
    auto bm = cv::StereoBM::create(p.range.numDisparities, p.blockSize);
    bm->setMinDisparity(p.range.minDisparity);
    bm->setPreFilterType(p.preFilterType == PreFilter::XSobel ? cv::StereoBM::PREFILTER_XSOBEL
                                                              : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
    bm->setPreFilterSize(p.preFilterSize);
    bm->setPreFilterCap(p.preFilterCap);
    bm->setTextureThreshold(p.textureThreshold);
    bm->setUniquenessRatio(p.uniquenessRatio);
    bm->setSpeckleWindowSize(p.speckleWindowSize);
    bm->setSpeckleRange(16 * p.speckleRange); // our pixels in StereoBM's 1/16 px
    bm->setDisp12MaxDiff(p.disp12MaxDiff);
    return bm;
}

} // namespace stereoavoid
