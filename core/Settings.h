#pragma once

#include "core/DecisionParameters.h"
#include "core/DisparityReader.h"

namespace stereoavoid {

// The disparity search range of the matcher; also bounds a map read from a file.
struct SearchRange {
    int minDisparity = 0;
    int numDisparities = 256;

    int maxDisparity() const { return minDisparity + numDisparities - 1; }
    bool operator==(const SearchRange &) const = default;
};

// Every setting an operator can give on the command line or in a profile.
struct Settings {
    DecisionParameters decision;
    DisparityEncoding disparityEncoding;
    SearchRange searchRange;

    // The decision parameters with the search range's largest disparity filled in.
    DecisionParameters decisionParameters() const
    {
        DecisionParameters p = decision;
        p.maxDisparity = searchRange.maxDisparity();
        return p;
    }
};

} // namespace stereoavoid
