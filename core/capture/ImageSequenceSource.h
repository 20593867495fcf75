#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/PacedClock.h"
#include "core/io/StereoPairListing.h"

#include <vector>

namespace stereoavoid {

// Stereo pairs from image files: one pair, a folder of pairs, the bundled sample.
class ImageSequenceSource : public FrameSource
{
public:
    struct Options {
        bool loop = false;
        double framesPerSecond = 0.0; // 0: as fast as they are asked for
        std::string calibrationFile;  // one that belongs to these images, if known
    };

    ImageSequenceSource(std::vector<StereoPairFiles> pairs, std::string description, Options options);
    ImageSequenceSource(std::vector<StereoPairFiles> pairs, std::string description)
        : ImageSequenceSource(std::move(pairs), std::move(description), Options{})
    {
    }

    // A folder in any layout listStereoPairs() knows.
    static std::expected<std::unique_ptr<ImageSequenceSource>, std::string> fromFolder(const std::string &folder,
                                                                                       Options options);

    std::string description() const override { return m_description; }
    std::chrono::microseconds framePeriod() const override { return m_clock.period(); }
    std::string calibrationFile() const override { return m_options.calibrationFile; }
    std::size_t size() const { return m_pairs.size(); }

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    std::vector<StereoPairFiles> m_pairs;
    std::string m_description;
    Options m_options;
    std::size_t m_next = 0;
    PacedClock m_clock;
};

} // namespace stereoavoid
