#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/calibration/StereoCalibrator.h"

#include <opencv2/core.hpp>

#include <QDialog>
#include <QImage>
#include <QString>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace stereoavoid {

// Calibrates a stereo camera from chessboard pairs, for use beside a running source: show() it
// (never exec() while streaming). Pairs come from a folder or from the live source (one at a
// time, or collected automatically while the operator moves the board);
// each is shown with its corners drawn and why it was rejected, the accepted corners are painted
// onto one frame to show the coverage, and Calibrate runs off the GUI thread. Then the figures,
// a rectified pair with rows drawn across, Save... and calibrationReady.
class CalibrationWizard : public QDialog
{
    Q_OBJECT

public:
    // Behind the buttons, so that tests never block on a modal file dialog. An empty answer is a
    // cancel.
    struct Choosers {
        std::function<QString(QWidget *parent)> folder;
        std::function<QString(QWidget *parent)> saveFile;
    };

    // The newest raw (unrectified) pair of the running source, and its sequence number.
    struct LiveFrame {
        cv::Mat left;
        cv::Mat right;
        long long sequence = -1;
    };
    using LiveSource = std::function<std::optional<LiveFrame>()>;

    explicit CalibrationWizard(QWidget *parent = nullptr);
    ~CalibrationWizard() override;

    void setChoosers(Choosers choosers);
    // Enables "Add live pair" and automatic collection; without one, pairs come from folders.
    void setLiveSource(LiveSource source);
    bool hasLiveSource() const { return static_cast<bool>(m_liveSource); }
    // How often automatic collection looks at the live source.
    void setAutoCollectInterval(std::chrono::milliseconds interval) { m_autoTimer.setInterval(interval); }
    bool isAutoCollecting() const { return m_autoTimer.isActive(); }
    // Automatically collected frames dropped: no board seen, or the same view as a kept pair.
    int autoSkipped() const { return m_autoSkipped; }
    void setBoard(const ChessboardSpec &board);
    ChessboardSpec board() const;

    int pairCount() const;
    // Of the pairs detected so far.
    int acceptedCount() const;
    // Corners are being detected or the calibration is running.
    bool isBusy() const { return m_pendingDetections > 0 || m_calibrating; }
    const std::optional<CalibrationOutcome> &outcome() const { return m_outcome; }
    // The last error shown (empty when the last step went well).
    const QString &lastError() const { return m_lastError; }

public slots:
    void chooseFolder();
    // Adds the folder's pairs (listStereoPairs' layouts) and detects their corners in the
    // background; false (with the message shown) when the folder has no pairs.
    bool loadFolder(const QString &folder);
    // A pair from the live source; the images are copied.
    void addPair(const cv::Mat &left, const cv::Mat &right);
    // The live source's newest pair; false (with the message shown) when it has none yet.
    bool addLivePair();
    // Takes a live pair at every interval while the board moves. Collected frames without a
    // board, or showing the board where a kept pair already does, are dropped, so that the list
    // holds only views that add to the calibration.
    void setAutoCollect(bool on);
    void clearPairs();
    void calibrate();
    void save();
    // Writes the calibration (OpenCV YAML, readCalibration reads it back).
    bool saveTo(const QString &path);

signals:
    void pairDetected(int index);
    void calibrationFinished(bool succeeded);
    // After a calibration (savedPath empty), and again once it is saved.
    void calibrationReady(const stereoavoid::StereoCalibration &calibration, const QString &savedPath);

private:
    struct Pair;
    class Jobs;

    void buildUi();
    void queueDetection(int index);
    void addLiveFrame(const LiveFrame &frame, bool automatic);
    void collectTick();
    int indexOf(quint64 id) const;
    // An accepted pair whose left-image board lies within a few pixels of this one's; -1: none.
    int sameViewAs(int index) const;
    void removePair(int index);
    void detected(quint64 id, quint64 generation, cv::Mat left, cv::Mat right, PairOutcome outcome, QImage thumbnail);
    void calibrated(quint64 generation, std::expected<CalibrationOutcome, std::string> result, QImage preview);
    void boardChanged();
    void invalidateOutcome();
    void updateCoverage();
    void updateState();
    void showError(const QString &message);
    QString pairText(const Pair &pair) const;

    Choosers m_choosers;
    std::vector<Pair> m_pairs;
    std::optional<CalibrationOutcome> m_outcome;
    QString m_lastError;
    int m_pendingDetections = 0;
    bool m_calibrating = false;
    int m_liveCount = 0;
    quint64 m_nextPairId = 0;
    LiveSource m_liveSource;
    QTimer m_autoTimer;
    long long m_lastLiveSequence = -1;
    int m_autoSkipped = 0;
    QString m_lastSkipReason;
    // Bumped whenever the pairs or the board change: results of older work are dropped.
    std::shared_ptr<std::atomic<quint64>> m_generation;

    QSpinBox *m_cols = nullptr;
    QSpinBox *m_rows = nullptr;
    QDoubleSpinBox *m_square = nullptr;
    QPushButton *m_chooseFolder = nullptr;
    QPushButton *m_clear = nullptr;
    QPushButton *m_addLive = nullptr;
    QCheckBox *m_autoCollect = nullptr;
    QPushButton *m_calibrate = nullptr;
    QPushButton *m_save = nullptr;
    QListWidget *m_list = nullptr;
    QLabel *m_coverage = nullptr;
    QLabel *m_status = nullptr;
    QLabel *m_figures = nullptr;
    QLabel *m_preview = nullptr;

    // Last member: destroyed first, so that the worker has stopped before anything it reports to.
    std::unique_ptr<Jobs> m_jobs;
};

} // namespace stereoavoid
