#pragma once

#include "core/decision/DecisionParameters.h"
#include "core/settings/CameraSettings.h"
#include "core/disparity/DisparityEncoding.h"
#include "core/stereo/MatcherParameters.h"

namespace stereoavoid {

// Every setting an operator can give on the command line or in a profile.
struct Settings {
    DecisionParameters decision;
    DisparityEncoding disparityEncoding;
    MatcherParameters matcher;
    // 1, 2 or 4: frames are rectified and matched at 1/downscale of the camera's resolution, and
    // every pixel setting above (T, the search range, tolerances) is in pixels at that resolution.
    int downscale = 1;
    // Exposure, gain, shutter, white balance for a camera that has them: set when a source opens.
    // Not in the parameter table (no range of their own: each camera has its own); profiles carry
    // them in their "camera" object, recordings and the last run's settings do not.
    CameraSettings camera;

    // How to read a map file: with the search range's smallest disparity, below which a stored
    // value is no disparity.
    DisparityEncoding disparityFileEncoding() const
    {
        DisparityEncoding e = disparityEncoding;
        e.minDisparity = matcher.range.minDisparity;
        return e;
    }

    // The decision parameters with the search range's largest disparity filled in.
    DecisionParameters decisionParameters() const
    {
        DecisionParameters p = decision;
        p.maxDisparity = matcher.range.maxDisparity();
        return p;
    }
};

} // namespace stereoavoid
