#pragma once

#include "core/calibration/BoardCoverage.h"
#include "core/calibration/StereoCalibrator.h"

#include <opencv2/core.hpp>

#include <QObject>

#include <atomic>
#include <expected>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// A collected board whose corners lie this close (mean, as a share of the image width) to a kept
// pair's adds nothing: the operator has not moved it.
inline constexpr double kSameViewShare = 0.03;

// Both pairs show the board found with the same corner count, and the left corners lie within
// kSameViewShare of a's image width of each other on average.
bool sameView(const PairOutcome &a, const PairOutcome &b);

// The newest raw (unrectified) pair of a running source, and its sequence number (-1: none).
struct LiveStereoFrame {
    cv::Mat left;
    cv::Mat right;
    long long sequence = -1;
};

// Reads one image file; errors name the file (readImage in io is one).
using CalibrationImageReader = std::function<std::expected<cv::Mat, std::string>(const std::string &path)>;

struct CalibrationPair {
    quint64 id = 0; // stable while pairs before it are removed
    std::string name;
    bool automatic = false; // collected: dropped when it adds nothing
    std::string leftPath;   // empty for a pair given in memory
    std::string rightPath;
    CalibrationImageReader read; // for a pair given as files
    cv::Mat left; // empty until read
    cv::Mat right;
    std::optional<PairOutcome> outcome; // empty until detected
};

// A picture of a calibration, made from the first pair it used (the wizard's rectified pair).
using CalibrationPreview = std::function<cv::Mat(const StereoCalibration &calibration, const cv::Mat &left,
                                                 const cv::Mat &right)>;

// The chessboard pairs a calibration is made from, and the calibration. Each pair is detected on
// one worker thread as it comes, and judged: used, or rejected and why. Collected live frames
// are kept only when they add a view (see collect()). calibrate() runs on the same worker. Results
// come back as signals on the session's thread; a result of work queued before the pairs or the
// board changed is dropped.
class CalibrationSession : public QObject
{
    Q_OBJECT

public:
    explicit CalibrationSession(QObject *parent = nullptr);
    ~CalibrationSession() override;

    // Other inner corners detect every pair again; another square size voids the calibration only.
    void setBoard(const ChessboardSpec &board);
    const ChessboardSpec &board() const { return m_board; }

    // A pair whose images `read` reads on the worker (addFolderPairs in io adds a folder's).
    void addFiles(const std::string &name, const std::string &leftPath, const std::string &rightPath,
                  CalibrationImageReader read);
    // A pair taken by the operator ("live N", or "live N (frame S)"); the images are copied.
    void addLiveFrame(const LiveStereoFrame &frame);
    // A frame collected while the board moves. It is not taken when the session is busy, or the
    // frame is empty or the last one taken; once detected it is dropped when no board is found in
    // it or a used pair has the same view (sameView). True when it was taken.
    bool collect(const LiveStereoFrame &frame);
    void clear();

    int pairCount() const { return static_cast<int>(m_pairs.size()); }
    const CalibrationPair &pair(int index) const;
    // Of the pairs detected so far.
    int acceptedCount() const;
    // A used pair (other than index) with the same view as the pair at index; -1 when none.
    int sameViewAs(int index) const;
    BoardCoverage coverage() const;

    int pendingDetections() const { return m_pendingDetections; }
    bool isCalibrating() const { return m_calibrating; }
    bool isBusy() const { return m_pendingDetections > 0 || m_calibrating; }
    // Collected frames dropped since clear(), and why the last one was ("NAME, reason").
    int droppedCount() const { return m_dropped; }
    const std::string &lastDropReason() const { return m_lastDropReason; }

    // Calibrates from the pairs detected so far, on the worker; false when busy or without pairs.
    bool calibrate();
    const std::optional<CalibrationOutcome> &outcome() const { return m_outcome; }
    // Made on the worker after each calibration that succeeds: a rectified pair needs the stereo
    // module above this one, and takes too long for the GUI thread.
    void setPreview(CalibrationPreview make) { m_makePreview = std::move(make); }
    // The last calibration's picture; empty without one.
    const cv::Mat &preview() const { return m_preview; }
    // Why the last calibration failed; empty after one that succeeded.
    const std::string &calibrationError() const { return m_calibrationError; }

signals:
    void pairAdded(int index);
    // The pair is being detected (again): its verdict is gone.
    void detectionStarted(int index);
    void pairDetected(int index);
    // A collected pair that added nothing was removed from index.
    void pairDropped(int index);
    void cleared();
    // The calibration no longer stands (the pairs or the board changed).
    void outcomeVoided();
    // On success the pairs' verdicts are the calibration's (with per-pair errors).
    void calibrationFinished(bool succeeded);

private:
    class Worker;

    void add(CalibrationPair pair);
    void queueDetection(int index);
    void detected(quint64 id, quint64 generation, cv::Mat left, cv::Mat right, PairOutcome outcome);
    void calibrated(quint64 generation, std::expected<CalibrationOutcome, std::string> result, cv::Mat preview);
    void voidOutcome();
    int indexOf(quint64 id) const;

    ChessboardSpec m_board;
    std::vector<CalibrationPair> m_pairs;
    std::optional<CalibrationOutcome> m_outcome;
    std::string m_calibrationError;
    CalibrationPreview m_makePreview;
    cv::Mat m_preview;
    int m_pendingDetections = 0;
    bool m_calibrating = false;
    quint64 m_nextPairId = 0;
    int m_liveCount = 0;
    long long m_lastLiveSequence = -1;
    int m_dropped = 0;
    std::string m_lastDropReason;
    // Bumped whenever the pairs or the board change: results of older work are dropped.
    std::atomic<quint64> m_generation{0};
    // Last member: destroyed first, so that the worker has stopped before anything it reports to.
    std::unique_ptr<Worker> m_worker;
};

} // namespace stereoavoid
