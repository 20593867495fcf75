#pragma once

#include "core/settings/ParameterTable.h"
#include "core/settings/Settings.h"
#include "core/calibration/StereoCalibration.h"

#include <QString>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QScrollArea;
class QSlider;
class QSpinBox;

namespace stereoavoid {

// Where the panel asks for profile file names; tests put a fake here so that no modal dialog
// ever blocks them. An empty path means the operator cancelled.
class ProfileDialogs
{
public:
    virtual ~ProfileDialogs();
    virtual QString askSavePath(QWidget *parent, const QString &suggested) = 0;
    virtual QString askOpenPath(QWidget *parent) = 0;
};

// The tuning panel, built from parameterTable(): one group box per group, one row per
// parameter, the editor of each row named after its key ("band" holds "band-top" and
// "band-bottom"; the threshold's distance is "threshold-metres"). Edits apply live.
class ParameterPanel : public QWidget
{
    Q_OBJECT

public:
    explicit ParameterPanel(QWidget *parent = nullptr);
    ~ParameterPanel() override;

    // Shows these settings without emitting settingsChanged.
    void setSettings(const Settings &settings);
    // The last valid settings: while the panel shows a combination the matcher would refuse,
    // this stays at the one before it.
    Settings settings() const { return m_accepted; }

    // With a calibration (the camera's, at full size), T can also be read and entered as a
    // distance (Z = f B / d, f at the processed resolution). A change of downscale factor keeps
    // that distance and says what T in pixels became.
    void setCalibration(const std::optional<StereoCalibration> &calibration);
    void setProfileDialogs(std::shared_ptr<ProfileDialogs> dialogs);
    // The mount the source knows (a simulated camera's): with it, the ground modes need no mount given.
    // The mount rows' "not given" then shows the source's value.
    void setSourceMount(std::optional<CameraMount> mount);
    // The processed frames' height, so that a band holding no row is refused (0: not known yet).
    void setFrameHeight(int height) { m_frameHeight = height; }

public slots:
    void resetToDefaults();
    void saveProfileAs();
    void loadProfileFrom();

signals:
    void settingsChanged(const stereoavoid::Settings &settings);
    void profileMessage(const QString &message);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    struct Row {
        const ParameterSpec *spec = nullptr;
        QSlider *slider = nullptr;
        QSpinBox *integer = nullptr;
        QDoubleSpinBox *real = nullptr;
        QComboBox *choice = nullptr;
        QDoubleSpinBox *top = nullptr;
        QDoubleSpinBox *bottom = nullptr;
        // Integer rows take the values offset + k * period (odd and multiple-of rules).
        int offset = 0;
        int period = 1;
        // Real rows: one slider position is this much.
        double sliderStep = 1.0;
        // Optional real rows: the spin box value that means "not given".
        double unsetValue = 0.0;
    };

    QWidget *buildGroup(std::string_view group, QWidget *parent);
    QWidget *buildEditor(Row &row, QWidget *parent);
    void connectRow(const Row &row);
    void guardWheel(QWidget *editor);
    void alignNumberBoxes();

    void edit(const ParameterSpec &spec, const ParameterValue &value);
    void editThresholdMetres(double metres);
    void showValues();
    void showMetres();
    // Emits the shown settings when they can work (the matcher accepts them, T is reachable, the
    // band holds a row); shows why not otherwise, and the last good settings stay in force.
    void accept();
    void showMessage(const QString &message, bool error);
    QString downscaleMessage(const Settings &before, const Settings &after) const;

    Settings m_shown;
    Settings m_accepted;
    std::optional<StereoCalibration> m_calibration;
    std::optional<CameraMount> m_sourceMount;
    std::shared_ptr<ProfileDialogs> m_dialogs;
    bool m_filling = false;
    int m_frameHeight = 0;

    std::vector<Row> m_rows;
    QScrollArea *m_scroll = nullptr;
    QDoubleSpinBox *m_thresholdMetres = nullptr;
    QFormLayout *m_metresForm = nullptr; // the row holding it, shown when calibrated
    QWidget *m_metresLine = nullptr;
    QLabel *m_message = nullptr;
    QString m_lastProfilePath;
};

} // namespace stereoavoid
