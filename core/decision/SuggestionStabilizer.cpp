#include "core/decision/SuggestionStabilizer.h"

namespace stereoavoid {

Direction SuggestionStabilizer::update(Direction raw, std::int64_t timestampMs)
{
    if (!m_held) {
        m_held = raw; // the first frame has nothing to hold against
        m_candidate.reset();
        return raw;
    }
    if (raw == *m_held) {
        m_candidate.reset(); // the held direction came back: the challenger starts over
        return *m_held;
    }
    if (raw == Direction::Rotate || raw == Direction::Stop) {
        // Fails safe: turning away from a blocked view or stopping is never delayed; only the
        // way back to a direction is held.
        m_held = raw;
        m_candidate.reset();
        return raw;
    }
    if (!m_candidate || *m_candidate != raw) {
        m_candidate = raw;
        m_candidateFrames = 0;
        m_candidateSinceMs = timestampMs;
    }
    ++m_candidateFrames;
    const bool framesHeld = m_candidateFrames >= m_options.holdFrames;
    const bool timeHeld = timestampMs - m_candidateSinceMs >= m_options.holdMs;
    if (framesHeld && timeHeld) {
        m_held = raw;
        m_candidate.reset();
    }
    return *m_held;
}

void SuggestionStabilizer::reset()
{
    m_held.reset();
    m_candidate.reset();
    m_candidateFrames = 0;
}

} // namespace stereoavoid
