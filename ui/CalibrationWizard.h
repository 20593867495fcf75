#pragma once

#include "core/StereoCalibration.h"
#include "core/StereoCalibrator.h"

#include <opencv2/core.hpp>

#include <QDialog>
#include <QImage>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace stereoavoid {

// Calibrates a stereo camera from chessboard pairs, for use beside a running source: show() it
// (never exec() while streaming). Pairs come from a folder or from the live source (addPair);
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

    explicit CalibrationWizard(QWidget *parent = nullptr);
    ~CalibrationWizard() override;

    void setChoosers(Choosers choosers);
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
    void detected(int index, quint64 generation, cv::Mat left, cv::Mat right, PairOutcome outcome, QImage thumbnail);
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
    // Bumped whenever the pairs or the board change: results of older work are dropped.
    std::shared_ptr<std::atomic<quint64>> m_generation;

    QSpinBox *m_cols = nullptr;
    QSpinBox *m_rows = nullptr;
    QDoubleSpinBox *m_square = nullptr;
    QPushButton *m_chooseFolder = nullptr;
    QPushButton *m_clear = nullptr;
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
