#pragma once

#include "core/settings/Settings.h"
#include "core/capture/FrameSource.h"
#include "core/capture/PacedClock.h"

#include <optional>
#include <vector>

namespace stereoavoid {

// Plays back a session written by SessionRecorder (replay:DIR): at the recorded pace, at a
// chosen rate, or as fast as frames are asked for (and so frame by frame when paused and
// stepped). Frames whose line or images did not make it to disk are skipped.
class ReplaySource : public FrameSource
{
public:
    struct Options {
        double framesPerSecond = -1.0; // < 0: the recorded pace; 0: as fast as asked; > 0: this rate
        bool loop = false;
    };

    static std::expected<std::unique_ptr<ReplaySource>, std::string> fromFolder(const std::string &folder, Options options);

    std::string description() const override { return "replay:" + m_folder; }
    std::string calibrationFile() const override { return m_calibrationFile; }
    std::size_t size() const { return m_frames.size(); }
    const std::optional<Settings> &recordedSettings() const { return m_settings; }

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    struct Frame {
        std::string left, right, origin;
        std::int64_t timestampUs = 0;
    };

    ReplaySource() = default;

    std::string m_folder;
    std::string m_calibrationFile;
    std::optional<Settings> m_settings;
    std::vector<Frame> m_frames;
    Options m_options;
    std::size_t m_next = 0;
    PacedClock m_clock;
};

} // namespace stereoavoid
