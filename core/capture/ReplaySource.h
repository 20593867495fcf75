#pragma once

#include "core/settings/Settings.h"
#include "core/capture/PairListSource.h"

#include <optional>

namespace stereoavoid {

// Plays back a session written by SessionRecorder (replay:DIR): at the recorded pace, at a
// chosen rate, or as fast as frames are asked for (and so frame by frame when paused and
// stepped). Frames whose line or images did not make it to disk are skipped, and so are gap
// lines (frames the recorder left out).
class ReplaySource : public PairListSource
{
public:
    struct Options {
        double framesPerSecond = -1.0; // < 0: the recorded pace; 0: as fast as asked; > 0: this rate
        bool loop = false;
    };

    static std::expected<std::unique_ptr<ReplaySource>, std::string> fromFolder(const std::string &folder, Options options);

    std::string description() const override { return "replay:" + m_folder; }
    std::string calibrationFile() const override { return m_calibrationFile; }
    std::size_t size() const { return pairs().size(); }
    const std::optional<Settings> &recordedSettings() const { return m_settings; }

protected:
    std::chrono::microseconds gapBefore(std::size_t index) const override;

private:
    ReplaySource()
        : PairListSource("the recording")
    {
    }

    std::string m_folder;
    std::string m_calibrationFile;
    std::optional<Settings> m_settings;
    bool m_recordedPace = false;
};

} // namespace stereoavoid
