#pragma once

#include "core/capture/CameraList.h"
#include "core/capture/FrameSource.h"

#include <QWidget>

#include <functional>
#include <memory>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace stereoavoid {

class FileDialogs;

// What the operator asked to open.
struct SourceChoice {
    QString spec;         // sample, dc1394[:GUID], v4l2:N, video:FILE, dir:PATH, replay:DIR; empty for a pair
    QString left, right;  // a pair of image files
    bool loop = false;
    double framesPerSecond = -1.0; // < 0: the source's own pace
    bool swapLeftRight = false;    // --swap-left-right: a camera or video wired the other way round
};

// Choosing the source (sample, camera, pair, folder, video, recording), playing, pausing,
// stepping and recording, and the source's state (searching, streaming, reconnecting,
// failed: why) shown in place, never as a dialog. The camera picker lists what --list-cameras
// lists; the search runs on a thread of its own (opening V4L2 devices takes time).
class SourcePanel : public QWidget
{
    Q_OBJECT

public:
    explicit SourcePanel(QWidget *parent = nullptr);

    void setFileDialogs(std::shared_ptr<FileDialogs> dialogs);
    // How cameras are found: listCameras() unless a test gives another.
    using CameraFinder = std::function<CameraSearch()>;
    void setCameraFinder(CameraFinder finder) { m_cameraFinder = std::move(finder); }
    // Searches again; the picker fills when the search ends (cameraSearchFinished).
    void findCameras();
    bool isSearchingCameras() const { return m_searchingCameras; }
    void setStatus(const SourceStatus &status);
    void setMessage(const QString &message, bool error);
    void setPlaying(bool playing);
    void setRecording(bool recording);
    void setCurrentSource(const QString &description);
    // While a source opens in the background, "Open source" becomes "Cancel opening".
    void setOpening(bool opening);
    bool isOpening() const { return m_opening; }
    bool isPlaying() const;
    QString lastMessage() const { return m_lastMessage; }

    // The choice the panel's fields describe now.
    SourceChoice choice() const;
    // Fills the fields from a choice, so that choice() gives it back.
    void showChoice(const SourceChoice &choice);

signals:
    void openRequested(const stereoavoid::SourceChoice &choice);
    void cancelOpenRequested();
    void playToggled(bool playing);
    void stepRequested();
    void recordToggled(bool recording);
    void cameraSearchFinished();

private:
    void updateFields();
    void showCameras(const CameraSearch &search);
    void pickCamera(int index);
    void browse(QLineEdit *field, bool folder, const QString &filter);

    std::shared_ptr<FileDialogs> m_dialogs;
    CameraFinder m_cameraFinder;
    bool m_searchingCameras = false;
    bool m_camerasSearched = false;
    QComboBox *m_kind = nullptr;
    QComboBox *m_cameras = nullptr;
    QPushButton *m_findCameras = nullptr;
    QLineEdit *m_path = nullptr;
    QPushButton *m_browse = nullptr;
    QLineEdit *m_right = nullptr;
    QPushButton *m_browseRight = nullptr;
    QCheckBox *m_loop = nullptr;
    QCheckBox *m_swap = nullptr;
    QDoubleSpinBox *m_fps = nullptr;
    QPushButton *m_open = nullptr;
    bool m_opening = false;
    QPushButton *m_play = nullptr;
    QPushButton *m_step = nullptr;
    QPushButton *m_record = nullptr;
    QLabel *m_current = nullptr;
    QLabel *m_state = nullptr;
    QString m_lastMessage;
};

} // namespace stereoavoid
