#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/PacedClock.h"

#include <cstdint>
#include <string>
#include <vector>

namespace stereoavoid {

// Plays a list of image-file pairs in order, once or in a loop, paced by a clock: what a folder
// of images (ImageSequenceSource) and a recording (ReplaySource) have in common.
class PairListSource : public FrameSource
{
protected:
    struct Pair {
        std::string left, right;
        std::string origin;
        std::int64_t timestampUs = 0; // when it was captured, if known
    };

    // `ending` names what ends in the end-of-stream message: "the sequence", "the recording".
    explicit PairListSource(std::string ending)
        : m_ending(std::move(ending))
    {
    }

    // framesPerSecond > 0 paces the pairs; otherwise they come as fast as they are asked for.
    void setPairs(std::vector<Pair> pairs, bool loop, double framesPerSecond);
    const std::vector<Pair> &pairs() const { return m_pairs; }

    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;
    // How long after the previous pair the one at `index` is due: by default one frame period.
    virtual std::chrono::microseconds gapBefore(std::size_t index) const;

private:
    std::string m_ending;
    std::vector<Pair> m_pairs;
    bool m_loop = false;
    std::size_t m_next = 0;
    PacedClock m_clock;
};

} // namespace stereoavoid
