#pragma once

#include "core/settings/Settings.h"
#include "core/calibration/StereoCalibration.h"
#include "core/capture/FrameSource.h"

#include <QFile>
#include <QString>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <expected>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace stereoavoid {

// Records raw pairs losslessly as a session that ReplaySource plays back:
//   DIR/session.json   source, calibration file, parameters in force, start time
//   DIR/frames.jsonl   one line per completed frame: sequence, timestamp, origin, file names;
//                      and gap lines, {"missing":[12,13],"camera_skipped":4}, for what is not in it
//   DIR/frames/NNNNNN_left.png, NNNNNN_right.png
// Every file is written whole and then renamed into place, and a frame's line is appended only
// after both images are in place, so a recording killed at any moment replays every frame that
// was completed. A write that fails (a full disk) stops the recording with a message.
//
// PNG encoding and writing run on the recorder's own thread, fed by a bounded queue: record()
// never waits for the disk. A pair that finds the queue full is left out, counted and listed
// in the next gap line. Thread-safe: record() from the capture thread, the rest from any one.
class SessionRecorder
{
public:
    using ImageWriter = std::function<std::expected<void, std::string>(const QString &path, const cv::Mat &image)>;
    // Called on the recorder's thread when a failed write stopped the recording.
    using StopListener = std::function<void(const std::string &message)>;

    struct Options {
        std::size_t queueCapacity = 8;              // pairs waiting to be written
        std::chrono::milliseconds stopLimit{3000}; // stop() waits this long for the queue, then abandons it
        ImageWriter writeImage;                     // none: pngWriter(); tests slow it down
    };

    SessionRecorder();
    explicit SessionRecorder(Options options);
    ~SessionRecorder();
    SessionRecorder(const SessionRecorder &) = delete;
    SessionRecorder &operator=(const SessionRecorder &) = delete;

    // Encodes losslessly and writes the file whole.
    static ImageWriter pngWriter();

    std::expected<void, std::string> start(const QString &folder, const std::string &sourceDescription,
                                           const Settings &settings,
                                           const std::optional<StereoCalibration> &calibration);
    // Queues the pair and returns at once; false when it was left out (queue full, not recording).
    // `cameraSkipped`: frames the camera skipped just before this one, never numbered.
    bool record(const CapturedPair &pair, long long cameraSkipped = 0);
    // For a producer that must not drop (offline runs): true when the queue has room or the
    // recording is over, false when `timeout` ran out.
    bool waitForRoom(std::chrono::milliseconds timeout);
    // Writes what is queued (up to the stop limit) and closes. Returns the number of queued
    // pairs abandoned at the limit; they are listed as missing.
    long long stop();

    void setStopListener(StopListener listener);
    // From the next start() on.
    void setOptions(Options options);

    bool isRecording() const { return m_accepting.load(); }
    long long framesRecorded() const { return m_recorded.load(); }
    // Of this recording: pairs left out because the queue was full, or abandoned at stop().
    long long framesDropped() const { return m_dropped.load(); }

private:
    struct Queued {
        CapturedPair pair;
        std::vector<long long> missingBefore; // left out since the pair queued before this one
        long long cameraSkippedBefore = 0;
    };

    void writeLoop();
    std::expected<void, std::string> writeFrame(const Queued &item);
    std::expected<void, std::string> appendLines(const QByteArray &bytes);
    void failed(const std::string &message);

    std::mutex m_controlMutex; // start() and stop() one at a time; guards m_nextOptions
    Options m_nextOptions;
    Options m_options; // set by start() before the recording is accepting, then read-only

    std::mutex m_mutex; // guards the queue and the gap not yet written
    std::condition_variable m_queueChanged;
    std::deque<Queued> m_queue;
    std::vector<long long> m_missing; // left out since the last pair queued
    long long m_cameraSkipped = 0;
    StopListener m_listener;
    std::atomic<bool> m_accepting{false};
    std::atomic<long long> m_recorded{0};
    std::atomic<long long> m_dropped{0};

    // The recorder thread's alone while it runs.
    QString m_folder;
    QFile m_frames;
    std::thread m_thread;
};

} // namespace stereoavoid
