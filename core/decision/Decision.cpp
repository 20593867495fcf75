#include "core/decision/Decision.h"

namespace stereoavoid {

namespace {

constexpr std::array<int, kWindowCount> kTieOrder{CenterWindow, LeftWindow, RightWindow};

template <typename Key>
int argminWithTieOrder(const std::array<WindowSummary, kWindowCount> &windows, Key key)
{
    int best = kTieOrder[0];
    for (int k : kTieOrder) {
        if (key(windows[k]) < key(windows[best]))
            best = k;
    }
    return best;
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
    return directionOfWindow(argminWithTieOrder(windows, [](const WindowSummary &w) { return w.mean; }));
}

Direction decideThreshold(const std::array<WindowSummary, kWindowCount> &windows, double rate)
{
    if (windows[CenterWindow].fraction < rate)
        return Direction::Forward;
    return windows[RightWindow].mean < windows[LeftWindow].mean ? Direction::Right : Direction::Left;
}

Direction decideMulti(const std::array<WindowSummary, kWindowCount> &windows, double rate)
{
    const int best = argminWithTieOrder(windows, [](const WindowSummary &w) { return w.fraction; });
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
        result.summaries[k] = summarize(stats.windows[k], parameters.invalid, parameters.maxDisparity);
    result.decisions = decide(result.summaries, parameters.rate);
    result.suggestion = result.decisions.of(parameters.method);
    return result;
}

FrameDecision evaluate(const DisparityMap &map, const DecisionParameters &parameters)
{
    return evaluate(computeWindowStats(map, parameters.threshold, parameters.band), parameters);
}

} // namespace stereoavoid
