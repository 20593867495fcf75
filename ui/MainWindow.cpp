#include "ui/MainWindow.h"

#include "core/base/QtText.h"
#include "core/calibration/CalibrationReader.h"
#include "core/decision/NearestObstacle.h"
#include "core/settings/SettingsJson.h"
#include "core/decision/WindowHistogram.h"
#include "core/capture/SourceFactory.h"
#include "core/pipeline/FrameSources.h"
#include "ui/CalibrationWizard.h"
#include "ui/DecisionMasks.h"
#include "ui/ColorBar.h"
#include "ui/DisparityColorizer.h"
#include "ui/DisparityHistogram.h"
#include "ui/FieldKeyFilter.h"
#include "ui/ImageConversion.h"
#include "ui/ParameterPanel.h"
#include "ui/SavedWindowState.h"
#include "ui/StatusReadouts.h"
#include "ui/StopButton.h"
#include "ui/SuggestionTimeline.h"
#include "ui/SuggestionWidget.h"
#include "ui/TeleopPanel.h"
#include "core/sim/SimSource.h"
#include "core/stereo/Rectifier.h"
#include "ui/CameraPanel.h"
#include "ui/CoursePanel.h"
#include "ui/TeleopView.h"
#include "ui/ViewPair.h"
#include "ui/WindowOverlayView.h"
#include "ui/WindowStatsPanel.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QEventLoop>
#include <QGuiApplication>
#include <QScreen>
#include <QHBoxLayout>
#include <QJsonDocument>
#include <QLabel>
#include <QStandardPaths>
#include <QStatusBar>
#include <QVBoxLayout>

#include <cstring>

namespace stereoavoid {

namespace {

constexpr int kDisplayTickMs = 40; // at most 25 redraws a second, however fast results come

QDockWidget *dock(const QString &title, const QString &name, QWidget *content, QMainWindow *window)
{
    auto *d = new QDockWidget(title, window);
    d->setObjectName(name);
    d->setWidget(content);
    return d;
}

} // namespace

MainWindow::MainWindow(Pipeline &pipeline, const Settings &settings, QWidget *parent)
    : QMainWindow(parent)
    , m_pipeline(pipeline)
    , m_settings(settings)
{
    setWindowTitle(tr("StereoAvoid"));
    m_fieldKeys = new FieldKeyFilter(this);
    buildViews();
    buildDocks();
    buildMenusAndShortcuts();

    m_displayTick.setSingleShot(true);
    m_displayTick.setInterval(kDisplayTickMs);
    connect(&m_displayTick, &QTimer::timeout, this, &MainWindow::render);

    connect(&m_pipeline, &Pipeline::resultReady, this, &MainWindow::onResult);
    connect(&m_link, &SuggestionLink::stateChanged, this, [this](const TeleopState &state) {
        m_suggestion->setTeleopState(state);
        m_stopButton->setLatched(state.operatorStop);
        m_pipeline.setOperatorStop(state.operatorStop); // a simulated robot stops too
        m_pipeline.setDriveHold(m_link.options().hold);
        if (m_teleopView)
            m_teleopView->setTeleopState(state);
    });
    connect(m_stopButton, &StopButton::stopRequested, m_stopAction, &QAction::trigger);
    connect(m_stopButton, &StopButton::releaseRequested, m_releaseAction, &QAction::trigger);
    connect(&m_pipeline, &Pipeline::sourceStatusChanged, m_sourcePanel, &SourcePanel::setStatus);
    connect(&m_pipeline, &Pipeline::errorOccurred, this, [this](const QString &message) {
        m_sourceFailed = true;
        m_sourcePanel->setMessage(message, true);
        statusBar()->showMessage(message, 10000);
    });
    connect(&m_pipeline, &Pipeline::sourceEnded, this, [this](const QString &message) {
        if (!m_sourceFailed) // an error stays in sight: it says why the source ended where it did
            m_sourcePanel->setMessage(tr("ended: %1").arg(message), false);
    });
    connect(&m_pipeline, &Pipeline::recordingStopped, this, [this](const QString &message) {
        m_sourcePanel->setRecording(false);
        m_sourcePanel->setMessage(message, true);
    });

    applySettings(m_settings);
    restoreUiState();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildViews()
{
    // The two views at one scale, the colour bar outside both; stacked or side by side, whichever
    // shows the images larger until the operator chooses.
    m_views = new ViewPair(this);
    m_referenceView = m_views->referenceView();
    m_referenceView->setTitle(tr("Reference (left, rectified)"));
    m_referenceView->setShowStatistics(false);
    m_disparityView = m_views->disparityView();
    m_disparityView->setTitle(tr("Disparity"));
    m_colorBar = m_views->colorBar();
    connect(m_views, &ViewPair::stackedChanged, this, [this](bool stacked) {
        if (m_stackAction)
            m_stackAction->setChecked(stacked);
    });

    // The top row: a map that makes no sense is said there, never left to look like free space;
    // the operator's STOP is always there, in the central widget, which no dock can cover or hide.
    m_mapWarning = new QLabel(this);
    m_mapWarning->setObjectName(QStringLiteral("mapWarning"));
    m_mapWarning->setWordWrap(true);
    m_mapWarning->setStyleSheet(QStringLiteral("background: #b00020; color: white; font-weight: bold; padding: 4px;"));
    m_mapWarning->hide();
    m_stopButton = new StopButton(this);
    auto *top = new QHBoxLayout;
    top->setContentsMargins(0, 2, 2, 2);
    top->setSpacing(6);
    top->addWidget(m_mapWarning, 1);
    top->addStretch(0);
    top->addWidget(m_stopButton, 0, Qt::AlignRight | Qt::AlignVCenter);
    auto *central = new QWidget(this);
    auto *column = new QVBoxLayout(central);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addLayout(top);
    column->addWidget(m_views, 1);
    setCentralWidget(central);

    for (WindowOverlayView *view : {m_referenceView, m_disparityView}) {
        connect(view, &WindowOverlayView::cursorMoved, this, [this](QPoint pixel) {
            m_cursor = pixel;
            m_referenceView->setCursorPosition(pixel);
            m_disparityView->setCursorPosition(pixel);
            m_readouts->showCursor(m_shown, m_cursor, m_shown ? m_shown->frame.report.calibration : m_calibration);
        });
    }
}

void MainWindow::buildDocks()
{
    auto *decision = new QWidget(this);
    auto *decisionLayout = new QVBoxLayout(decision);
    m_suggestion = new SuggestionWidget(decision);
    m_windowStats = new WindowStatsPanel(decision);
    m_timeline = new SuggestionTimeline(decision);
    m_timeline->setObjectName(QStringLiteral("timeline"));
    decisionLayout->addWidget(m_suggestion, 3);
    decisionLayout->addWidget(m_windowStats);
    decisionLayout->addWidget(m_timeline, 1);
    QDockWidget *suggestionDock = dock(tr("Suggestion"), QStringLiteral("suggestionDock"), decision, this);
    addDockWidget(Qt::RightDockWidgetArea, suggestionDock);

    m_parameters = new ParameterPanel(this);
    m_parameters->setObjectName(QStringLiteral("parameterPanel"));
    auto *tuningDock = dock(tr("Tuning"), QStringLiteral("tuningDock"), m_parameters, this); // it scrolls itself
    connect(m_parameters, &ParameterPanel::settingsChanged, this, [this](const Settings &s) { applySettings(s); });
    connect(m_parameters, &ParameterPanel::profileMessage, this,
            [this](const QString &message) { statusBar()->showMessage(message, 8000); });

    m_sourcePanel = new SourcePanel(this);
    m_sourcePanel->setObjectName(QStringLiteral("sourcePanel"));
    auto *sourceDock = dock(tr("Source"), QStringLiteral("sourceDock"), m_sourcePanel, this);
    connect(m_sourcePanel, &SourcePanel::openRequested, this, [this](const SourceChoice &c) { openSource(c); });
    connect(m_sourcePanel, &SourcePanel::cancelOpenRequested, this, &MainWindow::cancelOpening);
    connect(m_sourcePanel, &SourcePanel::playToggled, this, [this](bool playing) {
        if (playing)
            m_pipeline.resume();
        else
            m_pipeline.pause();
    });
    connect(m_sourcePanel, &SourcePanel::stepRequested, this, &MainWindow::stepFrame);
    connect(m_sourcePanel, &SourcePanel::recordToggled, this, [this](bool record) {
        if (!record) {
            m_pipeline.stopRecording();
            m_sourcePanel->setMessage(tr("recording stopped"), false);
            return;
        }
        const QString base = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
        const QString folder = QDir(base.isEmpty() ? QDir::homePath() : base)
                                   .filePath(QStringLiteral("stereo-avoid-%1")
                                                 .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
        if (auto started = m_pipeline.startRecording(folder); !started) {
            m_sourcePanel->setRecording(false);
            m_sourcePanel->setMessage(qs(started.error()), true);
            return;
        }
        m_sourcePanel->setRecording(true);
        m_sourcePanel->setMessage(tr("recording into %1").arg(folder), false);
    });

    m_teleopPanel = new TeleopPanel(m_link, this);
    auto *teleopDock = dock(tr("Teleoperation"), QStringLiteral("teleopDock"), m_teleopPanel, this);
    connect(m_teleopPanel, &TeleopPanel::teleopViewRequested, this, &MainWindow::openTeleopView);

    m_cameraPanel = new CameraPanel(this);
    auto *cameraDock = dock(tr("Camera"), QStringLiteral("cameraDock"), m_cameraPanel, this);
    connect(m_cameraPanel, &CameraPanel::errorOccurred, this,
            [this](const QString &message) { statusBar()->showMessage(message, 10000); });
    // What the camera took goes into the settings, so that a saved profile carries it.
    connect(m_cameraPanel, &CameraPanel::cameraFeatureChanged, this, [this](CameraFeature feature, const CameraFeatureValue &value) {
        m_settings.camera[feature] = value;
        m_parameters->setSettings(m_settings);
    });

    m_histogram = new DisparityHistogram(this);
    m_histogram->setObjectName(QStringLiteral("histogram"));
    auto *histogramDock = dock(tr("Histograms"), QStringLiteral("histogramDock"), m_histogram, this);

    // The suggestion stays in sight on the right; source, tuning and histograms share the left,
    // so that the images keep most of a small screen.
    addDockWidget(Qt::LeftDockWidgetArea, sourceDock);
    tabifyDockWidget(sourceDock, tuningDock);
    tabifyDockWidget(tuningDock, histogramDock);
    tabifyDockWidget(histogramDock, teleopDock);
    tabifyDockWidget(teleopDock, cameraDock);
    m_coursePanel = new CoursePanel(this);
    m_courseDock = dock(tr("Course"), QStringLiteral("courseDock"), m_coursePanel, this);
    tabifyDockWidget(cameraDock, m_courseDock);
    sourceDock->raise();
    // The six tabs down the side: across the bottom they held the left docks wider than any of
    // their panels needs, and still cut every title short.
    setTabPosition(Qt::LeftDockWidgetArea, QTabWidget::West);
    // As narrow as they go without clipping (each stops at its minimum): the images get the rest.
    resizeDocks({sourceDock, suggestionDock}, {300, 300}, Qt::Horizontal);

    m_readouts = std::make_unique<StatusReadouts>(statusBar());
}

void MainWindow::restoreUiState()
{
    const SavedWindowState saved = SavedWindowState::read();
    if (!restoreGeometry(saved.geometry)) {
        // First start: most of the screen, and never more than a 1024x768 one can show.
        const QRect screen = QGuiApplication::primaryScreen() ? QGuiApplication::primaryScreen()->availableGeometry()
                                                              : QRect(0, 0, 1024, 768);
        resize(std::max(1000, screen.width() * 9 / 10), std::max(700, screen.height() * 9 / 10));
        if (screen.width() < 1100)
            resize(screen.size() - QSize(16, 40));
    }
    restoreState(saved.dockState);
    if (saved.stacked)
        setStacked(*saved.stacked);
    m_tintAction->setChecked(saved.tintAbove);
    m_teleopPanel->setOptions(saved.teleop); // the watchdog read with its default and clamped (SPEC 5)
    if (saved.udpTarget)
        m_teleopPanel->setTarget(*saved.udpTarget);
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    cancelOpening();
    SavedWindowState saved;
    saved.geometry = saveGeometry();
    saved.dockState = saveState();
    saved.stacked = m_views->arrangement();
    saved.tintAbove = m_tintAction->isChecked();
    saved.udpTarget = m_teleopPanel->target();
    saved.teleop = m_link.options();
    saved.lastSettingsJson = QString::fromUtf8(QJsonDocument(settingsToJson(m_settings)).toJson(QJsonDocument::Compact));
    saved.write();
    if (m_teleopView)
        m_teleopView->close();
    QMainWindow::closeEvent(event);
}

void MainWindow::setStacked(bool stacked)
{
    m_views->setArrangement(stacked);
    if (m_stackAction && m_stackAction->isChecked() != stacked)
        m_stackAction->setChecked(stacked);
}

bool MainWindow::isStacked() const { return m_views->isStacked(); }

Settings MainWindow::settings() const { return m_settings; }

void MainWindow::applySettings(const Settings &settings)
{
    if (auto applied = m_pipeline.setSettings(settings); !applied) {
        statusBar()->showMessage(qs(applied.error()), 8000);
        m_parameters->setSettings(m_settings); // the panel goes back to what is in force
        return;
    }
    if (!(settings.camera == m_settings.camera))
        m_cameraPanel->apply(settings.camera); // a profile's camera settings
    m_settings = settings;
    if (!(m_parameters->settings().decision == settings.decision && m_parameters->settings().matcher == settings.matcher))
        m_parameters->setSettings(settings);
    m_colorBar->setRange(settings.matcher.range.minDisparity, settings.matcher.range.maxDisparity());
    m_colorBar->setThreshold(settings.decision.threshold);
    updateDepthScale();
    m_timeline->setSelectedMethod(settings.decision.method);
    if (m_link.state().sequence < 0)
        m_link.setMethod(settings.decision.method); // with a frame, the re-decided one switches it
}

void MainWindow::selectMethod(DecisionMethod method)
{
    Settings s = m_settings;
    s.decision.method = method;
    applySettings(s);
}

CalibrationWizard *MainWindow::openCalibrationWizard()
{
    // Non-modal: the pipeline goes on while the operator calibrates.
    auto *wizard = new CalibrationWizard(this);
    wizard->setAttribute(Qt::WA_DeleteOnClose);
    wizard->setLiveSource([this]() -> std::optional<CalibrationWizard::LiveFrame> {
        const std::optional<PipelineResult> &newest = m_latest ? m_latest : m_shown;
        if (!newest || newest->frame.rawLeft.empty())
            return std::nullopt;
        return CalibrationWizard::LiveFrame{newest->frame.rawLeft, newest->frame.rawRight, newest->frame.report.frame};
    });
    connect(wizard, &CalibrationWizard::calibrationReady, this,
            [this](const StereoCalibration &calibration, const QString &savedPath) {
                m_userCalibration = true;
                useCalibration(calibration, savedPath.isEmpty() ? tr("new calibration (not saved yet)") : savedPath);
            });
    wizard->show();
    return wizard;
}

void MainWindow::useCalibration(std::optional<StereoCalibration> calibration, const QString &origin)
{
    m_calibration = calibration;
    m_pipeline.setCalibration(calibration);
    m_parameters->setCalibration(calibration);
    updateDepthScale();
    if (!origin.isEmpty())
        statusBar()->showMessage(tr("calibration: %1").arg(origin), 8000);
}

void MainWindow::updateDepthScale()
{
    // Disparities are in pixels at the processed size; the scale is Z d, the depth at 1 px.
    if (m_calibration)
        m_colorBar->setDepthScale(depthAtDownscale(*m_calibration, 1.0, m_settings.downscale));
    else
        m_colorBar->setDepthScale(std::nullopt);
}

bool MainWindow::loadCalibration(const QString &path)
{
    auto calibration = readCalibration(path.toStdString());
    if (!calibration) {
        m_sourcePanel->setMessage(qs(calibration.error()), true);
        return false;
    }
    setChosenCalibration(std::move(*calibration), path);
    return true;
}

void MainWindow::setChosenCalibration(std::optional<StereoCalibration> calibration, const QString &origin)
{
    m_userCalibration = true;
    useCalibration(std::move(calibration), origin);
}

bool MainWindow::openSource(const SourceChoice &choice)
{
    SourceOptions options;
    options.loop = choice.loop;
    options.framesPerSecond = choice.framesPerSecond;
    options.swapLeftRight = choice.swapLeftRight;
    // The camera settings of the command line or a profile, for a camera; files take none.
    if (checkCameraSettings(choice.spec.toStdString(), m_settings.camera))
        options.camera = m_settings.camera;
    const auto refuse = [this](SourceError::Kind kind, const QString &message) {
        m_openFailure = SourceError{kind, message.toStdString()};
        m_sourcePanel->setMessage(message, true); // the current source stays
        return false;
    };
    if (choice.spec.isEmpty() && (choice.left.isEmpty() || choice.right.isEmpty()))
        return refuse(SourceError::Kind::BadSpec, tr("a stereo pair needs a left and a right image"));
    auto opened = openInBackground(choice, options);
    if (!opened)
        return refuse(opened.error().kind, qs(opened.error().message));
    std::unique_ptr<FrameSource> source = std::move(*opened);
    QString description;
    description = qs(source->description());
    if (!m_userCalibration) {
        // A calibration that comes with the source and cannot be read is refused with it, as
        // headless refuses it: frames would otherwise play unrectified without a word.
        std::optional<StereoCalibration> calibration;
        if (const std::string file = source->calibrationFile(); !file.empty()) {
            auto read = readCalibration(file);
            if (!read) {
                source->close();
                return refuse(SourceError::Kind::Unavailable, qs(read.error()));
            }
            calibration = std::move(*read);
        }
        useCalibration(std::move(calibration), QString());
    }
    m_openFailure = {};
    m_sourceFailed = false;
    // The pipeline keeps the source until the next setSource(): the panel lets go of the old one first.
    CameraControls *controls = source->cameraControls();
    m_cameraPanel->setControls(nullptr, QString());
    auto *sim = dynamic_cast<SimSource *>(source.get());
    m_sourceMount = source->cameraMount();
    m_parameters->setSourceMount(m_sourceMount);
    m_coursePanel->setSource(nullptr);
    m_pipeline.setDriveHold(m_link.options().hold);
    m_pipeline.setSource(std::move(source));
    m_cameraPanel->setControls(controls, description);
    m_coursePanel->setSource(sim);
    if (sim)
        m_courseDock->raise();
    if (!m_pipeline.isRunning())
        m_pipeline.start();
    m_sourcePanel->setCurrentSource(description);
    m_sourcePanel->showChoice(choice);
    m_sourceDescription = description;
    m_suggestion->setUnavailable(tr("waiting for the first frame"));
    m_link.reset(); // nothing held over from the old source
    if (m_teleopView)
        m_teleopView->clear(tr("waiting for the first frame"));
    return true;
}

std::expected<std::unique_ptr<FrameSource>, SourceError> MainWindow::openInBackground(const SourceChoice &choice,
                                                                             const SourceOptions &options)
{
    if (m_waitingOpen) { // the operator asked for another source meanwhile: that one is dropped
        m_opening.cancel();
        m_waitingOpen->quit();
    }
    SourceOpening::Open open = m_sourceFactory ? std::bind(m_sourceFactory, choice, options) : SourceOpening::Open([choice, options] {
        return choice.spec.isEmpty() ? openPairSource(choice.left.toStdString(), choice.right.toStdString(), options)
                                     : openFrameSource(choice.spec.toStdString(), options);
    });
    std::optional<SourceOpening::Opened> outcome;
    QEventLoop wait; // the window goes on meanwhile: a camera takes seconds to open
    m_opening.start(std::move(open), [&](SourceOpening::Opened o) {
        outcome = std::move(o);
        wait.quit();
    });
    const QString message = m_sourcePanel->lastMessage();
    m_sourcePanel->setOpening(true);
    m_sourcePanel->setMessage(tr("opening %1 ...").arg(choice.spec.isEmpty() ? choice.left : choice.spec), false);
    m_waitingOpen = &wait;
    wait.exec();
    if (m_waitingOpen == &wait) {
        m_waitingOpen = nullptr;
        m_sourcePanel->setOpening(false);
        m_sourcePanel->setMessage(message, false);
    }
    if (!outcome)
        return std::unexpected(SourceError{SourceError::Kind::Unavailable,
                                           tr("opening cancelled; the source before stays").toStdString()});
    if (!*outcome)
        return std::unexpected(outcome->error());
    return std::move(**outcome);
}

void MainWindow::cancelOpening()
{
    m_opening.cancel();
    if (m_waitingOpen)
        m_waitingOpen->quit();
}

void MainWindow::togglePause()
{
    const bool playing = !m_sourcePanel->isPlaying();
    m_sourcePanel->setPlaying(playing);
    if (playing)
        m_pipeline.resume();
    else
        m_pipeline.pause();
}

void MainWindow::stepFrame()
{
    m_sourcePanel->setPlaying(false);
    m_pipeline.step();
}

void MainWindow::onResult(const PipelineResult &result)
{
    m_latest = result;
    if (!result.decisionOnly) {
        m_link.feed(result.frame, result.measurements.latencyMs); // every fresh result, drawn or not
        m_readouts->countResult();
    } else if (result.frame.report.parameters.method != m_link.state().method) {
        m_link.switchMethod(result.frame); // the new method's outcome at once, not the old one held
    }
    if (m_renderEveryResult)
        render();
    else if (!m_displayTick.isActive())
        m_displayTick.start();
}

void MainWindow::renderNow()
{
    m_displayTick.stop();
    render();
}

void MainWindow::render()
{
    if (!m_latest)
        return;
    const PipelineResult result = std::move(*m_latest);
    m_latest.reset();
    const FrameResult &frame = result.frame;
    const FrameReport &report = frame.report;

    const DisparityColorizer colorizer(m_settings.matcher.range.minDisparity, m_settings.matcher.range.maxDisparity());
    // The full-size rectified image (in colour when the camera's is); the map and the windows are
    // drawn over it at the processed size, scaled to it.
    const QImage reference = toQImage(frame.view.empty() ? frame.reference : frame.view.image());
    m_views->setImageSize(reference.size());
    m_referenceView->setFrame(reference, report);
    // The tint and the histograms read what the counts read: the filled map.
    const DisparityMap &decided = frame.decisionMap.empty() ? frame.disparity : frame.decisionMap;
    m_disparityView->setFrame(colorizer.colorize(m_rawMapAction->isChecked() ? frame.disparity : decided), report);
    const DecisionMasks masks = m_tintAction->isChecked()
        ? decisionMasks(decided, report.parameters.threshold, report.decision.ground.floor)
        : DecisionMasks{};
    m_disparityView->setAboveMask(masks.above);
    m_disparityView->setFloorMask(masks.floor);
    m_referenceView->setFloorMask(masks.floor);
    m_suggestion->setDecisions(report.decision.decisions, report.parameters.method);
    m_windowStats->setReport(report);
    m_coursePanel->refresh();
    const QStringList warnings = [&] {
        QStringList list;
        for (const std::string &w : report.warnings)
            list << qs(w);
        return list;
    }();
    m_mapWarning->setText(warnings.join(QLatin1Char('\n')));
    m_mapWarning->setVisible(!warnings.isEmpty());
    m_parameters->setFrameHeight(report.decision.stats.height);
    m_histogram->setHistograms(computeWindowHistograms(decided, report.decision.stats, report.parameters.maxDisparity),
                               report.parameters.maxDisparity, report.parameters.threshold);
    if (!result.decisionOnly)
        m_timeline->addSample(frame.captureTimestampUs / 1000, report.decision.decisions);

    m_readouts->showMetrics(result);
    if (m_teleopView && m_teleopView->isVisible())
        updateTeleopView(result, toQImage(frame.reference));
    m_shown = result;
    ++m_framesShown;
    // The frame's own calibration: at the processed size, as its disparities are.
    m_readouts->showCursor(m_shown, m_cursor, report.calibration);
    emit frameShown(result);
}

TeleopView *MainWindow::openTeleopView()
{
    if (!m_teleopView) {
        m_teleopView = new TeleopView(this);
        m_teleopView->setWindowFlag(Qt::Window);
        m_teleopView->setTeleopState(m_link.state());
        // Its STOP button, and Escape and Ctrl+R while it has the focus: the window's actions.
        m_teleopView->addActions({m_stopAction, m_releaseAction});
        connect(m_teleopView, &TeleopView::stopRequested, m_stopAction, &QAction::trigger);
        connect(m_teleopView, &TeleopView::releaseRequested, m_releaseAction, &QAction::trigger);
        // Back in the window, its keys work at once (where no window manager would activate it).
        connect(m_teleopView, &TeleopView::closed, this, [this] {
            raise();
            activateWindow();
        });
    }
    // The screen the operator window is on; the geometry also serves where no window manager
    // makes the window full screen.
    if (QScreen *screen = this->screen())
        m_teleopView->setGeometry(screen->geometry());
    m_teleopView->showFullScreen();
    m_teleopView->raise();
    m_teleopView->activateWindow();
    if (m_shown)
        updateTeleopView(*m_shown, toQImage(m_shown->frame.reference));
    return m_teleopView;
}

void MainWindow::updateTeleopView(const PipelineResult &result, const QImage &reference)
{
    const FrameResult &frame = result.frame;
    m_teleopView->setFrame(reference, frame.report);
    // A distance is what the matcher measured, never a filled hole's borrowed value.
    const auto nearest = nearestObstacleDisparity(frame.disparity, frame.report.decision.stats, CenterWindow,
                                                  frame.report.decision.ground.floor);
    std::optional<double> metres;
    if (const auto &calibration = frame.report.calibration; nearest && *nearest > 0.0 && calibration)
        metres = calibration->depthOf(*nearest); // at the processed size, as the map
    m_teleopView->setNearestObstacle(nearest, metres);
    QString status = tr("%1 | latency %2 ms").arg(m_sourceDescription).arg(result.measurements.latencyMs, 0, 'f', 0);
    if (m_link.isStreaming())
        status += tr(" | UDP to %1").arg(qs(m_link.target()));
    m_teleopView->setStatusLine(status);
}

void MainWindow::saveSnapshot()
{
    const QString base = QStandardPaths::writableLocation(QStandardPaths::PicturesLocation);
    const QString folder = base.isEmpty() ? QDir::homePath() : base;
    QDir().mkpath(folder);
    const QString path = QDir(folder).filePath(
        QStringLiteral("stereo-avoid-%1.png").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz"))));
    if (grab().save(path))
        statusBar()->showMessage(tr("snapshot saved: %1").arg(path), 8000);
    else
        statusBar()->showMessage(tr("%1: the snapshot cannot be written").arg(path), 8000);
}

} // namespace stereoavoid
