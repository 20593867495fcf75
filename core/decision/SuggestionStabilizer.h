#pragma once

#include "core/decision/Direction.h"

#include <cstdint>
#include <optional>

namespace stereoavoid {

// Hysteresis on the suggestion, to damp the hesitation the paper describes for the mean method:
// a new direction must persist for `holdFrames` frames and for `holdMs` milliseconds before the
// held suggestion changes to it. Zero for both: the held suggestion is the raw one. A change to
// rotate or stop is taken at once (it fails safe); a change back from them is held.
struct StabilizerOptions {
    int holdFrames = 0;
    std::int64_t holdMs = 0;
};

class SuggestionStabilizer
{
public:
    using Options = StabilizerOptions;

    explicit SuggestionStabilizer(Options options = {}) : m_options(options) {}
    void setOptions(Options options) { m_options = options; }
    const Options &options() const { return m_options; }

    // Feeds one frame's raw suggestion at `timestampMs`; returns the held suggestion.
    Direction update(Direction raw, std::int64_t timestampMs);
    std::optional<Direction> held() const { return m_held; }
    void reset();

private:
    Options m_options;
    std::optional<Direction> m_held;
    std::optional<Direction> m_candidate;
    int m_candidateFrames = 0;
    std::int64_t m_candidateSinceMs = 0;
};

} // namespace stereoavoid
