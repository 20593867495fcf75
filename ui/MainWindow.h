#pragma once

#include "core/settings/Settings.h"
#include "core/pipeline/Pipeline.h"
#include "core/pipeline/SourceOpening.h"
#include "core/teleop/SuggestionLink.h"
#include "ui/SourcePanel.h"

#include <QMainWindow>
#include <QTimer>

#include <functional>
#include <memory>
#include <optional>

class QDockWidget;
class QEventLoop;
class QLabel;

namespace stereoavoid {

class CalibrationWizard;
class ColorBar;
class CoursePanel;
class DisparityHistogram;
class FieldKeyFilter;
class ParameterPanel;
class StatusReadouts;
class StopButton;
class SuggestionTimeline;
class SuggestionWidget;
class TeleopPanel;
class CameraPanel;
class TeleopView;
class ViewPair;
class WindowOverlayView;
class WindowStatsPanel;

// The operator window: the rectified reference and the disparity map with the three windows,
// the suggestion with every method's outcome, per-window statistics, histograms and a timeline,
// the tuning panel and the source controls. It never waits for the camera or the matcher: the
// pipeline works on its own threads and hands results over as values. The operator's STOP is
// always in sight above the views (the central widget, which no dock can hide) and on Escape
// wherever the focus is; plain keys (Space, the arrows, 1/2/3) act on the run only while no field
// has the focus (FieldKeyFilter).
class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    MainWindow(Pipeline &pipeline, const Settings &settings, QWidget *parent = nullptr);
    ~MainWindow() override;

    // Opens a source and hands it to the pipeline; errors are shown in the source panel and the
    // current source stays (lastOpenFailure() says why, and of which kind). A source whose own
    // calibration cannot be read is refused, unless a calibration was chosen. The opening runs in
    // the background while the window goes on (processing events until it ends); the panel's
    // Cancel opening ends it.
    bool openSource(const SourceChoice &choice);
    const SourceError &lastOpenFailure() const { return m_openFailure; }
    void cancelOpening();
    bool isOpening() const { return m_waitingOpen != nullptr; }
    // Tests stand in a camera that takes its time; by default the source factory.
    using SourceFactory = std::function<SourceOpening::Opened(const SourceChoice &, const SourceOptions &)>;
    void setSourceFactory(SourceFactory factory) { m_sourceFactory = std::move(factory); }
    // A calibration chosen by the operator (overrides the one that came with the source).
    bool loadCalibration(const QString &path);
    // A calibration chosen on the command line, already read: it overrides the source's as
    // loadCalibration() does; none means that the source's is not read either.
    void setChosenCalibration(std::optional<StereoCalibration> calibration, const QString &origin);
    // The calibration wizard beside the window, fed with the source's raw pairs.
    CalibrationWizard *openCalibrationWizard();
    // The operator's choice of the views' arrangement; until one is made, whichever shows the
    // images larger.
    void setStacked(bool stacked);
    bool isStacked() const;

    Settings settings() const;
    const std::optional<StereoCalibration> &calibration() const { return m_calibration; }
    // The camera's mount as the current source knows it (a simulated course); empty for the others.
    const std::optional<CameraMount> &sourceMount() const { return m_sourceMount; }
    // Hands complete settings to the pipeline and the panels; a refused value leaves them as they were.
    void applySettings(const Settings &settings);
    SuggestionWidget *suggestionWidget() const { return m_suggestion; }
    // Hysteresis, watchdog and the suggestion stream; the teleoperation panel drives it.
    SuggestionLink &suggestionLink() { return m_link; }
    TeleopPanel *teleopPanel() const { return m_teleopPanel; }
    // The teleoperation view, full screen (created on first use).
    TeleopView *openTeleopView();
    TeleopView *teleopView() const { return m_teleopView; }
    SourcePanel *sourcePanel() const { return m_sourcePanel; }
    // The operator's STOP: the button above the views, and the action on Escape (Ctrl+R releases).
    StopButton *stopButton() const { return m_stopButton; }
    QAction *stopAction() const { return m_stopAction; }
    QAction *releaseAction() const { return m_releaseAction; }
    ViewPair *viewPair() const { return m_views; }
    ParameterPanel *parameterPanel() const { return m_parameters; }
    long long framesShown() const { return m_framesShown; }
    // The result on screen, if any.
    const std::optional<PipelineResult> &shownResult() const { return m_shown; }
    // Paints the newest result now instead of at the next display tick.
    void renderNow();
    // Every result drawn as it comes (screenshot runs), instead of the newest at each display tick.
    void setRenderEveryResult(bool every) { m_renderEveryResult = every; }

signals:
    // After a result has been drawn (for screenshot runs).
    void frameShown(const stereoavoid::PipelineResult &result);

public slots:
    void saveSnapshot();
    void togglePause();
    void stepFrame();
    void selectMethod(stereoavoid::DecisionMethod method);

protected:
    void closeEvent(QCloseEvent *event) override;

private:
    void buildViews();
    void buildDocks();
    void buildMenusAndShortcuts();
    void restoreUiState();
    void updateDepthScale(); // the colour bar's metres, at the processed size
    void useCalibration(std::optional<StereoCalibration> calibration, const QString &origin);
    void onResult(const PipelineResult &result);
    void render();
    void updateTeleopView(const PipelineResult &result, const QImage &reference);

    std::expected<std::unique_ptr<FrameSource>, SourceError> openInBackground(const SourceChoice &choice,
                                                                             const SourceOptions &options);

    Pipeline &m_pipeline;
    SourceOpening m_opening;
    QEventLoop *m_waitingOpen = nullptr;
    SourceFactory m_sourceFactory;
    SuggestionLink m_link;
    Settings m_settings;
    std::optional<StereoCalibration> m_calibration;
    std::optional<CameraMount> m_sourceMount;
    bool m_userCalibration = false;
    SourceError m_openFailure;
    bool m_sourceFailed = false; // the playing source had an error
    QString m_sourceDescription;

    ViewPair *m_views = nullptr;
    QLabel *m_mapWarning = nullptr;
    StopButton *m_stopButton = nullptr;
    WindowOverlayView *m_referenceView = nullptr;
    WindowOverlayView *m_disparityView = nullptr;
    ColorBar *m_colorBar = nullptr;
    SuggestionWidget *m_suggestion = nullptr;
    WindowStatsPanel *m_windowStats = nullptr;
    SuggestionTimeline *m_timeline = nullptr;
    DisparityHistogram *m_histogram = nullptr;
    ParameterPanel *m_parameters = nullptr;
    SourcePanel *m_sourcePanel = nullptr;
    TeleopPanel *m_teleopPanel = nullptr;
    CameraPanel *m_cameraPanel = nullptr; // the playing source's controls, or why there are none
    CoursePanel *m_coursePanel = nullptr; // the simulated course, when one plays
    QDockWidget *m_courseDock = nullptr;
    TeleopView *m_teleopView = nullptr;
    std::unique_ptr<StatusReadouts> m_readouts;
    QAction *m_tintAction = nullptr;
    QAction *m_rawMapAction = nullptr;
    QAction *m_stackAction = nullptr;
    QAction *m_stopAction = nullptr;
    QAction *m_releaseAction = nullptr;
    FieldKeyFilter *m_fieldKeys = nullptr;

    std::optional<PipelineResult> m_latest; // newest result, not yet drawn
    std::optional<PipelineResult> m_shown;  // what is on screen
    QTimer m_displayTick;                   // coalesces redraws
    QPoint m_cursor{-1, -1};
    long long m_framesShown = 0;
    bool m_renderEveryResult = false;
};

} // namespace stereoavoid
