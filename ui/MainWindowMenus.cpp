// The operator window's menus and keys: one place for every shortcut (README "The operator
// window" lists them). Escape (STOP) and Ctrl+R (release) work in every window of the program,
// whatever has the focus; Space and the arrows too, but only while no field has the focus
// (FieldKeyFilter gives plain keys to the field); the rest are the main window's.
#include "ui/MainWindow.h"

#include "ui/OperatorKeys.h"
#include "ui/StopButton.h"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenuBar>

#include <array>

namespace stereoavoid {

void MainWindow::buildMenusAndShortcuts()
{
    QMenu *file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("Open &calibration..."), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Stereo calibration"), QString(),
                                                          tr("Calibrations (*.yaml *.yml *.xml *.cal);;All files (*)"));
        if (!path.isEmpty())
            loadCalibration(path);
    });
    file->addAction(tr("Calibrate from &chessboards..."), this, &MainWindow::openCalibrationWizard);
    QAction *snapshot = file->addAction(tr("Save &snapshot"), this, &MainWindow::saveSnapshot);
    snapshot->setShortcut(QKeySequence::Save);
    file->addSeparator();
    QAction *quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu *view = menuBar()->addMenu(tr("&View"));
    m_stackAction = view->addAction(tr("&Stack the views"));
    m_stackAction->setCheckable(true);
    m_stackAction->setChecked(isStacked());
    m_stackAction->setObjectName(QStringLiteral("stackAction"));
    connect(m_stackAction, &QAction::triggered, this, [this](bool stacked) { setStacked(stacked); });
    m_tintAction = view->addAction(tr("&Tint pixels above T and the floor"));
    m_tintAction->setCheckable(true);
    m_tintAction->setChecked(true);
    connect(m_tintAction, &QAction::toggled, this, [this] { m_latest = m_latest ? m_latest : m_shown; render(); });
    // The view shows the map the decisions used; the matcher's own, holes and all, on request.
    m_rawMapAction = view->addAction(tr("Show the &raw map (before the fill)"));
    m_rawMapAction->setCheckable(true);
    m_rawMapAction->setObjectName(QStringLiteral("rawMapAction"));
    connect(m_rawMapAction, &QAction::toggled, this, [this] { m_latest = m_latest ? m_latest : m_shown; render(); });
    QAction *fullScreen = view->addAction(tr("&Full screen"));
    fullScreen->setShortcut(Qt::Key_F11);
    connect(fullScreen, &QAction::triggered, this, [this] { setWindowState(windowState() ^ Qt::WindowFullScreen); });
    QAction *teleop = view->addAction(tr("T&eleoperation view"), this, &MainWindow::openTeleopView);
    teleop->setShortcut(OperatorKeys::teleopView()); // the view leaves on the same key
    view->addSeparator();
    for (QDockWidget *d : findChildren<QDockWidget *>())
        view->addAction(d->toggleViewAction());

    QMenu *control = menuBar()->addMenu(tr("&Control"));
    // The operator's STOP first: latched by Escape wherever the focus is, released only on purpose.
    m_stopAction = control->addAction(tr("Operator &STOP"));
    m_stopAction->setObjectName(QStringLiteral("stopAction"));
    m_stopAction->setShortcuts(OperatorKeys::stop());
    connect(m_stopAction, &QAction::triggered, this, [this] { m_link.setOperatorStop(true); });
    m_releaseAction = control->addAction(tr("&Release the operator STOP"));
    m_releaseAction->setObjectName(QStringLiteral("releaseAction"));
    m_releaseAction->setShortcut(OperatorKeys::release());
    connect(m_releaseAction, &QAction::triggered, this, [this] { m_link.setOperatorStop(false); });
    control->addSeparator();
    QAction *pause = control->addAction(tr("&Pause / play"), this, &MainWindow::togglePause);
    pause->setObjectName(QStringLiteral("pauseAction"));
    pause->setShortcut(Qt::Key_Space);
    QAction *step = control->addAction(tr("&Step one frame"), this, &MainWindow::stepFrame);
    step->setObjectName(QStringLiteral("stepAction"));
    step->setShortcuts({QKeySequence(Qt::Key_Right), QKeySequence(Qt::Key_Left)});
    control->addSeparator();
    const std::array<std::pair<DecisionMethod, QString>, 3> methods{
        {{DecisionMethod::Mean, tr("Method: &mean")},
         {DecisionMethod::Threshold, tr("Method: &threshold")},
         {DecisionMethod::Multi, tr("Method: m&ulti-threshold")}}};
    for (std::size_t i = 0; i < methods.size(); ++i) {
        QAction *a = control->addAction(methods[i].second);
        a->setShortcut(QKeySequence(Qt::Key_1 + int(i)));
        const DecisionMethod method = methods[i].first;
        connect(a, &QAction::triggered, this, [this, method] { selectMethod(method); });
    }
    // In every window of the program (the teleoperation view, a floating dock, the calibration
    // wizard): STOP and its release always; pause and step while no field has the focus.
    for (QAction *a : {m_stopAction, m_releaseAction, pause, step})
        a->setShortcutContext(Qt::ApplicationShortcut);
}

} // namespace stereoavoid
