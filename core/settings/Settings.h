#pragma once

#include "core/decision/DecisionParameters.h"
#include "core/disparity/DisparityEncoding.h"
#include "core/stereo/MatcherParameters.h"

namespace stereoavoid {

// Every setting an operator can give on the command line or in a profile.
struct Settings {
    DecisionParameters decision;
    DisparityEncoding disparityEncoding;
    MatcherParameters matcher;

    // The decision parameters with the search range's largest disparity filled in.
    DecisionParameters decisionParameters() const
    {
        DecisionParameters p = decision;
        p.maxDisparity = matcher.range.maxDisparity();
        return p;
    }
};

} // namespace stereoavoid
