#pragma once

#include "core/decision/DecisionFill.h"
#include "core/decision/GroundParameters.h"

#include <optional>
#include <string_view>

namespace stereoavoid {

enum class DecisionMethod { Mean, Threshold, Multi };

// How a pixel without a disparity enters the window statistics (SPEC section 3).
enum class InvalidPolicy { Zero, Exclude, Obstacle };

// Rows used for the statistics, as fractions of the image height.
struct Band {
    double top = 0.0;
    double bottom = 1.0;

    bool operator==(const Band &) const = default;
};

// Everything the decision step needs; a complete value, copied per frame.
struct DecisionParameters {
    DecisionMethod method = DecisionMethod::Multi;
    double threshold = 120.0; // T, pixels of disparity
    double rate = 0.20;       // r, fraction of a window's pixels
    InvalidPolicy invalid = InvalidPolicy::Zero;
    Band band;
    // Largest disparity of the search range (min disparity + number of disparities - 1):
    // the value an invalid pixel takes under InvalidPolicy::Obstacle.
    double maxDisparity = 255.0;
    // The known-share guard (SPEC 4a): a window whose share of matched pixels is below this is
    // unknown and never an outcome; 0 gives the paper's exact behaviour.
    double minKnown = 0.25;
    // Floor pixels are not obstacles (SPEC 4b).
    GroundParameters ground;
    // Holes filled for the decision (SPEC 4d); the known share still reads the raw map.
    FillParameters fill;

    bool operator==(const DecisionParameters &) const = default;
};

std::string_view toString(DecisionMethod method);
std::optional<DecisionMethod> decisionMethodFromString(std::string_view text);
std::string_view toString(InvalidPolicy policy);
std::optional<InvalidPolicy> invalidPolicyFromString(std::string_view text);

} // namespace stereoavoid
