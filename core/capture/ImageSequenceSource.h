#pragma once

#include "core/capture/PairListSource.h"
#include "core/io/StereoPairListing.h"

#include <vector>

namespace stereoavoid {

// Stereo pairs from image files: one pair, a folder of pairs, the bundled sample.
class ImageSequenceSource : public PairListSource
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
    std::string calibrationFile() const override { return m_calibrationFile; }

protected:
    std::expected<void, std::string> openDevice() override;

private:
    std::string m_description;
    std::string m_calibrationFile;
};

} // namespace stereoavoid
