#pragma once

#include "core/calibration/CalibrationSession.h"
#include "core/calibration/StereoCalibration.h"
#include "core/calibration/StereoCalibrator.h"

#include <QDialog>
#include <QString>
#include <QTimer>

#include <chrono>
#include <functional>
#include <optional>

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
// a rectified pair with rows drawn across, Save... and calibrationReady. The widgets drive a
// CalibrationSession, which holds the pairs, their verdicts and the calibration.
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
    using LiveFrame = LiveStereoFrame;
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
    int autoSkipped() const { return m_session.droppedCount(); }
    void setBoard(const ChessboardSpec &board);
    ChessboardSpec board() const;

    int pairCount() const { return m_session.pairCount(); }
    // Of the pairs detected so far.
    int acceptedCount() const { return m_session.acceptedCount(); }
    // Corners are being detected or the calibration is running.
    bool isBusy() const { return m_session.isBusy(); }
    const std::optional<CalibrationOutcome> &outcome() const { return m_session.outcome(); }
    const CalibrationSession &session() const { return m_session; }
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
    void buildUi();
    void collectTick();
    void boardChanged();
    // The session's news, shown.
    void showAdded(int index);
    void showDetecting(int index);
    void showVerdict(int index);
    void removeDropped(int index);
    void showCalibration(bool succeeded);
    void clearFigures();
    void updateCoverage();
    void updateState();
    void showError(const QString &message);
    QString pairText(const CalibrationPair &pair) const;

    Choosers m_choosers;
    QString m_lastError;
    LiveSource m_liveSource;
    QTimer m_autoTimer;
    // A member, not a child: destroyed, its worker stopped, before the widgets it reports to.
    CalibrationSession m_session;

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
};

} // namespace stereoavoid
