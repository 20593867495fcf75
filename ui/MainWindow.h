#pragma once

#include "core/DisparityMap.h"
#include "core/Settings.h"

#include <QMainWindow>

#include <array>
#include <string>

class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace stereoavoid {

class DisparityView;

// The operator window: the disparity map with the three windows, the suggestion and the
// outcome of every method, with the decision parameters tunable live.
class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    explicit MainWindow(const Settings &settings, QWidget *parent = nullptr);

    void setDisparity(const DisparityMap &map, const std::string &source);
    void showError(const QString &message);
    const Settings &settings() const { return m_settings; }

public slots:
    void setDecisionParameters(const DecisionParameters &parameters);

private:
    void buildPanel();
    void reevaluate();

    Settings m_settings;
    DisparityMap m_map;
    std::string m_source;

    DisparityView *m_view = nullptr;
    QLabel *m_suggestion = nullptr;
    std::array<QLabel *, 3> m_methodOutcomes{};
    QComboBox *m_method = nullptr;
    QDoubleSpinBox *m_threshold = nullptr;
    QDoubleSpinBox *m_rate = nullptr;
    QComboBox *m_invalid = nullptr;
};

} // namespace stereoavoid
