#pragma once

#include "core/settings/Settings.h"
#include "core/capture/PairListSource.h"

#include <optional>

namespace stereoavoid {

// Plays back a session written by SessionRecorder (replay:DIR): at the recorded pace, at a
// chosen rate, or as fast as frames are asked for (and so frame by frame when paused and
// stepped). Frames whose line or images did not make it to disk are skipped, and so are gap
// lines (frames the recorder left out). A replay opens only files inside its folder (compared
// as canonical paths, so a symlink cannot lead out of it). A line that cannot be a frame (not
// JSON, a file name that is not a string, a file outside the folder) ends the recording there:
// the frames before it play, then grab() fails with "DIR/frames.jsonl:LINE: what is wrong";
// with none before it, fromFolder() fails with that message.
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
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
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
    std::string m_badLine;      // why the recording ends before the end of frames.jsonl; empty: it does not
    std::size_t m_taken = 0;    // pairs grabbed since open (the capture thread's alone)
    bool m_badLineSaid = false; // the bad line was reported since open
};

} // namespace stereoavoid
