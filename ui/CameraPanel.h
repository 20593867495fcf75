#pragma once

#include "core/capture/CameraControls.h"

#include <QString>
#include <QWidget>

#include <array>

class QCheckBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QSlider;

namespace stereoavoid {

// The camera's exposure, gain, shutter and white balance, for a dock beside the views: one row
// per feature with an "auto" check box and a slider with a spin box, whose range is the camera's
// own (CameraFeatureState). A source without controls, or a feature the camera lacks, leaves the
// rows disabled and says why. Changes go to the camera at once, on the GUI thread, through the
// source's CameraControls; a refusal is shown, signalled, and the camera's values are shown again.
class CameraPanel : public QWidget
{
    Q_OBJECT

public:
    explicit CameraPanel(QWidget *parent = nullptr);

    // The controls of the source now playing, or nullptr (files, the sample, no source); read at
    // once. The panel keeps the pointer: call setControls(nullptr, ...) before the source goes.
    void setControls(CameraControls *controls, const QString &sourceDescription);
    // Reads the camera again (after a reconnect, or a change made elsewhere).
    void refresh();
    // Camera settings from a profile, applied to the camera now; a refusal is said.
    void apply(const CameraSettings &settings);

    // What the operator set here since setControls(), for a profile to keep.
    const CameraSettings &settings() const { return m_settings; }
    // The line above the rows: the source, why there are no controls, or the last refusal.
    QString statusText() const;

signals:
    // A value the camera took.
    void cameraFeatureChanged(stereoavoid::CameraFeature feature, const stereoavoid::CameraFeatureValue &value);
    // A value the camera refused (out of its range, a mode it lacks), or a read that failed.
    void errorOccurred(const QString &message);

private:
    struct Row {
        CameraFeature feature = CameraFeature::Exposure;
        CameraFeatureState state;
        bool integral = true; // whole numbers: the slider steps by 1
        QCheckBox *automatic = nullptr;
        QSlider *slider = nullptr;
        QDoubleSpinBox *value = nullptr;
        QDoubleSpinBox *value2 = nullptr; // white balance only
        QLabel *reason = nullptr;
    };

    void buildRow(Row &row, int gridRow, QGridLayout *grid);
    void showRow(Row &row, const CameraFeatureState &state);
    void disableRow(Row &row, const QString &reason);
    void apply(Row &row);
    void sliderMoved(Row &row, int position);
    int sliderPosition(const Row &row, double value) const;

    CameraControls *m_controls = nullptr;
    QString m_description;
    CameraSettings m_settings;
    QLabel *m_status = nullptr;
    std::array<Row, std::size(kCameraFeatures)> m_rows;
};

} // namespace stereoavoid
