#include "core/decision/Decision.h"

namespace stereoavoid {

namespace {

constexpr std::array<int, kWindowCount> kTieOrder{CenterWindow, LeftWindow, RightWindow};

// The known window with the smallest key (ties in kTieOrder), or -1 when every window is unknown.
template <typename Key>
int argminOfKnown(const std::array<WindowSummary, kWindowCount> &windows, Key key)
{
    int best = -1;
    for (int k : kTieOrder) {
        if (!windows[k].unknown && (best < 0 || key(windows[k]) < key(windows[best])))
            best = k;
    }
    return best;
}

bool allUnknown(const std::array<WindowSummary, kWindowCount> &windows)
{
    return windows[LeftWindow].unknown && windows[CenterWindow].unknown && windows[RightWindow].unknown;
}

Direction directionOfWindow(int index)
{
    switch (index) {
    case LeftWindow: return Direction::Left;
    case RightWindow: return Direction::Right;
    default: return Direction::Forward;
    }
}

} // namespace

Direction Decisions::of(DecisionMethod method) const
{
    switch (method) {
    case DecisionMethod::Mean: return mean;
    case DecisionMethod::Threshold: return threshold;
    case DecisionMethod::Multi: return multi;
    }
    return multi;
}

Direction decideMean(const std::array<WindowSummary, kWindowCount> &windows)
{
    const int best = argminOfKnown(windows, [](const WindowSummary &w) { return w.mean; });
    return best < 0 ? Direction::Stop : directionOfWindow(best);
}

Direction decideThreshold(const std::array<WindowSummary, kWindowCount> &windows, double rate)
{
    if (allUnknown(windows))
        return Direction::Stop;
    const WindowSummary &left = windows[LeftWindow], &center = windows[CenterWindow], &right = windows[RightWindow];
    if (!center.unknown && center.fraction < rate)
        return Direction::Forward;
    if (left.unknown && right.unknown)
        return Direction::Rotate; // the center is blocked or unknown and no side is known
    if (left.unknown)
        return Direction::Right;
    if (right.unknown)
        return Direction::Left;
    return right.mean < left.mean ? Direction::Right : Direction::Left;
}

Direction decideMulti(const std::array<WindowSummary, kWindowCount> &windows, double rate)
{
    if (allUnknown(windows))
        return Direction::Stop;
    // An unknown window counts as fraction 1, which is never below r: it is never the outcome.
    const int best = argminOfKnown(windows, [](const WindowSummary &w) { return w.fraction; });
    if (windows[best].fraction < rate)
        return directionOfWindow(best);
    return Direction::Rotate;
}

Decisions decide(const std::array<WindowSummary, kWindowCount> &windows, double rate)
{
    return Decisions{decideMean(windows), decideThreshold(windows, rate), decideMulti(windows, rate)};
}

FrameDecision evaluate(const FrameStats &stats, const DecisionParameters &parameters)
{
    FrameDecision result;
    result.stats = stats;
    for (int k = 0; k < kWindowCount; ++k)
        result.summaries[k] = summarize(stats.windows[k], parameters.invalid, parameters.maxDisparity,
                                        parameters.minKnown);
    result.decisions = decide(result.summaries, parameters.rate);
    result.suggestion = result.decisions.of(parameters.method);
    return result;
}

FrameDecision evaluate(const DisparityMap &map, const DecisionParameters &parameters, GroundOutcome ground)
{
    if (parameters.fill.mode == FillMode::Off)
        return evaluate(map, map, parameters, std::move(ground));
    DisparityMap used;
    fillForDecision(map, parameters.fill, used);
    return evaluate(used, map, parameters, std::move(ground));
}

FrameDecision evaluate(const DisparityMap &used, const DisparityMap &raw, const DecisionParameters &parameters,
                       GroundOutcome ground)
{
    FrameDecision result =
        evaluate(computeWindowStats(used, parameters.threshold, parameters.band, ground.floor, &raw), parameters);
    result.ground = std::move(ground);
    return result;
}

} // namespace stereoavoid
