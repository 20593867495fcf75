#pragma once

#include "core/decision/DecisionParameters.h"
#include "core/decision/Direction.h"
#include "core/decision/WindowStats.h"

#include <array>

namespace stereoavoid {

// The outcome of every method for one map; the selected method's outcome is the suggestion.
struct Decisions {
    Direction mean = Direction::Forward;
    Direction threshold = Direction::Forward;
    Direction multi = Direction::Forward;

    Direction of(DecisionMethod method) const;
    bool operator==(const Decisions &) const = default;
};

// The three methods of SPEC section 4 on window summaries, so that published numbers can be fed
// in directly. Ties go to the center, then the left, then the right window. A window marked
// unknown (SPEC 4a) is never an outcome; when all three are, every method says stop.
Direction decideMean(const std::array<WindowSummary, kWindowCount> &windows);
Direction decideThreshold(const std::array<WindowSummary, kWindowCount> &windows, double rate);
Direction decideMulti(const std::array<WindowSummary, kWindowCount> &windows, double rate);
Decisions decide(const std::array<WindowSummary, kWindowCount> &windows, double rate);

// Statistics, summaries and all three decisions of one map.
struct FrameDecision {
    FrameStats stats;
    GroundOutcome ground;
    std::array<WindowSummary, kWindowCount> summaries{};
    Decisions decisions;
    Direction suggestion = Direction::Forward;
};

// SPEC 4d's steps on the matcher's raw map: the fill of parameters.fill, then statistics and
// decisions on the filled map with the known share from the raw one. With a ground outcome, its
// floor is labelled (SPEC 4b) and the outcome is kept in the result.
FrameDecision evaluate(const DisparityMap &map, const DecisionParameters &parameters, GroundOutcome ground = {});
// The same after the fill: `used` is `raw` filled (or `raw` itself when nothing was filled).
FrameDecision evaluate(const DisparityMap &used, const DisparityMap &raw, const DecisionParameters &parameters,
                       GroundOutcome ground);
FrameDecision evaluate(const FrameStats &stats, const DecisionParameters &parameters);

} // namespace stereoavoid
