#pragma once

#include "core/settings/Settings.h"
#include "core/calibration/StereoCalibration.h"
#include "core/capture/FrameSource.h"

#include <QFile>
#include <QString>

#include <expected>
#include <optional>
#include <string>

namespace stereoavoid {

// Records raw pairs losslessly as a session that ReplaySource plays back:
//   DIR/session.json   source, calibration file, parameters in force, start time
//   DIR/frames.jsonl   one line per completed frame: sequence, timestamp, origin, file names
//   DIR/frames/NNNNNN_left.png, NNNNNN_right.png
// Every file is written whole and then renamed into place, and a frame's line is appended only
// after both images are in place, so a recording killed at any moment replays every frame that
// was completed. A write that fails (a full disk) stops the recording with a message.
class SessionRecorder
{
public:
    std::expected<void, std::string> start(const QString &folder, const std::string &sourceDescription,
                                           const Settings &settings,
                                           const std::optional<StereoCalibration> &calibration);
    std::expected<void, std::string> record(const CapturedPair &pair);
    void stop();

    bool isRecording() const { return m_frames.isOpen(); }
    long long framesRecorded() const { return m_count; }

private:
    QString m_folder;
    QFile m_frames;
    long long m_count = 0;
};

} // namespace stereoavoid
