#include "ui/SourcePanel.h"

#include "core/sim/BundledCourses.h"
#include "ui/FileDialogs.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QPushButton>
#include <QThread>
#include <QVBoxLayout>

#include <algorithm>

namespace stereoavoid {

namespace {

enum Kind { Sample, Camera, UsbCamera, Pair, Folder, Video, Recording, Simulation };

const char *const kImages = "Images (*.png *.jpg *.jpeg *.pgm *.ppm *.bmp *.tif *.tiff)";

} // namespace

SourcePanel::SourcePanel(QWidget *parent)
    : QWidget(parent)
    , m_dialogs(std::make_shared<FileDialogs>())
    , m_cameraFinder(&listCameras)
{
    auto *layout = new QVBoxLayout(this);
    auto *form = new QFormLayout;
    m_kind = new QComboBox(this);
    m_kind->setObjectName(QStringLiteral("sourceKind"));
    m_kind->addItem(tr("Bundled sample (Bumblebee2 scenes)"), Sample);
    m_kind->addItem(tr("Bumblebee2 camera (IEEE-1394)"), Camera);
    m_kind->addItem(tr("USB side-by-side stereo camera"), UsbCamera);
    m_kind->addItem(tr("Stereo pair (two images)"), Pair);
    m_kind->addItem(tr("Folder of pairs"), Folder);
    m_kind->addItem(tr("Side-by-side video"), Video);
    m_kind->addItem(tr("Recording"), Recording);
    m_kind->addItem(tr("Simulated course (closed loop)"), Simulation);
    form->addRow(tr("Source"), m_kind);

    m_cameras = new QComboBox(this);
    m_cameras->setObjectName(QStringLiteral("cameraPicker"));
    m_cameras->setToolTip(tr("The cameras found on this machine, as --list-cameras lists them"));
    m_findCameras = new QPushButton(tr("Find"), this);
    m_findCameras->setObjectName(QStringLiteral("findCameras"));
    m_findCameras->setToolTip(tr("Search the IEEE-1394 bus and the V4L2 devices again"));
    auto *cameraRow = new QHBoxLayout;
    cameraRow->addWidget(m_cameras, 1);
    cameraRow->addWidget(m_findCameras);
    form->addRow(tr("Camera"), cameraRow);

    m_path = new QLineEdit(this);
    m_path->setObjectName(QStringLiteral("sourcePath"));
    m_browse = new QPushButton(tr("Browse..."), this);
    auto *pathRow = new QHBoxLayout;
    pathRow->addWidget(m_path, 1);
    pathRow->addWidget(m_browse);
    form->addRow(tr("Where"), pathRow);

    m_right = new QLineEdit(this);
    m_right->setObjectName(QStringLiteral("sourceRight"));
    m_browseRight = new QPushButton(tr("Browse..."), this);
    auto *rightRow = new QHBoxLayout;
    rightRow->addWidget(m_right, 1);
    rightRow->addWidget(m_browseRight);
    form->addRow(tr("Right image"), rightRow);

    m_loop = new QCheckBox(tr("Loop"), this);
    m_fps = new QDoubleSpinBox(this);
    m_fps->setRange(-1.0, 240.0);
    m_fps->setSpecialValueText(tr("own pace"));
    m_fps->setValue(-1.0);
    m_fps->setSuffix(tr(" fps"));
    m_fps->setToolTip(tr("Playback rate of files and recordings; 0 plays as fast as frames are processed."));
    auto *playbackRow = new QHBoxLayout;
    playbackRow->addWidget(m_loop);
    playbackRow->addWidget(m_fps, 1);
    form->addRow(tr("Playback"), playbackRow);
    m_swap = new QCheckBox(tr("Swap left and right"), this);
    m_swap->setObjectName(QStringLiteral("swapLeftRight"));
    m_swap->setToolTip(tr("Left and right the other way round, for a camera or video wired the other way (--swap-left-right); "
                          "it takes effect when the source is opened. Swapped cameras show as a map that makes no sense, "
                          "said above the views."));
    form->addRow(QString(), m_swap);
    layout->addLayout(form);

    m_open = new QPushButton(tr("Open source"), this);
    m_open->setObjectName(QStringLiteral("openSource"));
    layout->addWidget(m_open);

    auto *transport = new QHBoxLayout;
    m_play = new QPushButton(tr("Pause"), this);
    m_play->setObjectName(QStringLiteral("play"));
    m_play->setCheckable(true);
    m_play->setChecked(true);
    m_play->setToolTip(tr("Play or pause (Space)"));
    m_step = new QPushButton(tr("Step"), this);
    m_step->setObjectName(QStringLiteral("step"));
    m_step->setToolTip(tr("One more frame (Right arrow)"));
    m_record = new QPushButton(tr("Record"), this);
    m_record->setObjectName(QStringLiteral("record"));
    m_record->setCheckable(true);
    m_record->setToolTip(tr("Record the raw pairs losslessly as a session that can be replayed"));
    transport->addWidget(m_play);
    transport->addWidget(m_step);
    transport->addWidget(m_record);
    layout->addLayout(transport);

    m_current = new QLabel(this);
    m_current->setWordWrap(true);
    m_current->setObjectName(QStringLiteral("currentSource"));
    m_state = new QLabel(this);
    m_state->setWordWrap(true);
    m_state->setObjectName(QStringLiteral("sourceState"));
    m_state->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_current);
    layout->addWidget(m_state);
    layout->addStretch(1);

    connect(m_kind, &QComboBox::currentIndexChanged, this, &SourcePanel::updateFields);
    connect(m_findCameras, &QPushButton::clicked, this, &SourcePanel::findCameras);
    connect(m_cameras, &QComboBox::activated, this, &SourcePanel::pickCamera);
    connect(m_browse, &QPushButton::clicked, this, [this] {
        const int kind = m_kind->currentData().toInt();
        const bool folder = kind == Folder || kind == Recording;
        const QString filter = kind == Video        ? tr("Videos (*.avi *.mp4 *.mkv *.mov)")
                               : kind == Simulation ? tr("Courses (*.json)")
                                                    : tr(kImages);
        browse(m_path, folder, filter);
    });
    connect(m_browseRight, &QPushButton::clicked, this, [this] { browse(m_right, false, tr(kImages)); });
    connect(m_open, &QPushButton::clicked, this, [this] {
        if (m_opening)
            emit cancelOpenRequested();
        else
            emit openRequested(choice());
    });
    connect(m_play, &QPushButton::toggled, this, [this](bool playing) {
        m_play->setText(playing ? tr("Pause") : tr("Play"));
        emit playToggled(playing);
    });
    connect(m_step, &QPushButton::clicked, this, &SourcePanel::stepRequested);
    connect(m_record, &QPushButton::toggled, this, &SourcePanel::recordToggled);
    updateFields();
}

void SourcePanel::setFileDialogs(std::shared_ptr<FileDialogs> dialogs) { m_dialogs = std::move(dialogs); }

void SourcePanel::updateFields()
{
    const int kind = m_kind->currentData().toInt();
    const bool hasPath = kind != Sample;
    m_path->setEnabled(hasPath);
    m_browse->setEnabled(kind == Pair || kind == Folder || kind == Video || kind == Recording || kind == Simulation);
    m_right->setEnabled(kind == Pair);
    m_browseRight->setEnabled(kind == Pair);
    m_loop->setEnabled(kind == Folder || kind == Video || kind == Recording || kind == Pair);
    m_fps->setEnabled(kind != Camera && kind != UsbCamera);
    const bool camera = kind == Camera || kind == UsbCamera;
    m_cameras->setEnabled(camera && !m_searchingCameras);
    m_findCameras->setEnabled(camera && !m_searchingCameras);
    if (camera && !m_camerasSearched && !m_searchingCameras)
        findCameras();
    switch (kind) {
    case Camera: m_path->setPlaceholderText(tr("GUID (hex), empty: the only Bumblebee2")); break;
    case UsbCamera: m_path->setPlaceholderText(tr("device number, 0 for /dev/video0")); break;
    case Pair: m_path->setPlaceholderText(tr("left image")); break;
    case Folder: m_path->setPlaceholderText(tr("folder with NAME_left/NAME_right, leftNN/rightNN, left/ right/")); break;
    case Video: m_path->setPlaceholderText(tr("side-by-side video file")); break;
    case Recording: m_path->setPlaceholderText(tr("folder of a recorded session")); break;
    case Simulation:
        m_path->setPlaceholderText(tr("bundled: %1; or a course file (.json)")
                                       .arg(QString::fromStdString(bundledCourseList())));
        break;
    default: m_path->setPlaceholderText(QString()); break;
    }
}

void SourcePanel::findCameras()
{
    if (m_searchingCameras)
        return;
    m_searchingCameras = true;
    m_cameras->clear();
    m_cameras->addItem(tr("Searching for cameras..."));
    updateFields();
    // The thread outlives the panel if it must: it posts its result only to a panel that exists.
    auto result = std::make_shared<CameraSearch>();
    QThread *search = QThread::create([finder = m_cameraFinder, result] { *result = finder(); });
    const QPointer<SourcePanel> panel(this);
    connect(search, &QThread::finished, search, [panel, search, result] {
        search->deleteLater();
        if (panel)
            panel->showCameras(*result);
    });
    search->start();
}

void SourcePanel::showCameras(const CameraSearch &search)
{
    m_searchingCameras = false;
    m_camerasSearched = true;
    m_cameras->clear();
    QStringList problems;
    for (const std::string &problem : search.problems)
        problems << QString::fromStdString(problem);
    if (search.cameras.empty()) {
        m_cameras->addItem(problems.isEmpty() ? tr("no camera found")
                                              : tr("no camera found (%1)").arg(problems.join(QStringLiteral("; "))));
    } else {
        m_cameras->addItem(tr("%n camera(s) found: choose one", nullptr, static_cast<int>(search.cameras.size())));
        for (const CameraListing &camera : search.cameras)
            m_cameras->addItem(QString::fromStdString(formatCameraListing(camera)), QString::fromStdString(camera.spec));
    }
    m_cameras->setToolTip(problems.isEmpty() ? tr("The cameras found on this machine, as --list-cameras lists them")
                                             : problems.join(QLatin1Char('\n')));
    updateFields();
    emit cameraSearchFinished();
}

void SourcePanel::pickCamera(int index)
{
    const QString spec = m_cameras->itemData(index).toString();
    if (spec.isEmpty())
        return;
    SourceChoice picked = choice();
    picked.spec = spec;
    picked.left.clear();
    picked.right.clear();
    showChoice(picked);
}

void SourcePanel::browse(QLineEdit *field, bool folder, const QString &filter)
{
    const QString chosen = folder ? m_dialogs->openFolder(this, tr("Choose a folder"))
                                  : m_dialogs->openFile(this, tr("Choose a file"), filter);
    if (!chosen.isEmpty())
        field->setText(chosen);
}

SourceChoice SourcePanel::choice() const
{
    SourceChoice c;
    c.loop = m_loop->isEnabled() && m_loop->isChecked();
    c.framesPerSecond = m_fps->isEnabled() ? m_fps->value() : -1.0;
    c.swapLeftRight = m_swap->isChecked();
    const QString path = m_path->text().trimmed();
    switch (m_kind->currentData().toInt()) {
    case Sample: c.spec = QStringLiteral("sample"); break;
    case Camera: c.spec = path.isEmpty() ? QStringLiteral("dc1394") : QStringLiteral("dc1394:") + path; break;
    case UsbCamera: c.spec = QStringLiteral("v4l2:") + (path.isEmpty() ? QStringLiteral("0") : path); break;
    case Pair:
        c.left = path;
        c.right = m_right->text().trimmed();
        break;
    case Folder: c.spec = QStringLiteral("dir:") + path; break;
    case Video: c.spec = QStringLiteral("video:") + path; break;
    case Recording: c.spec = QStringLiteral("replay:") + path; break;
    case Simulation: c.spec = QStringLiteral("sim:") + (path.isEmpty() ? QStringLiteral("corridor") : path); break;
    }
    return c;
}

void SourcePanel::showChoice(const SourceChoice &c)
{
    // The inverse of choice(): a source opened elsewhere (the command line) shows as if chosen here.
    int kind = Sample;
    QString path;
    const qsizetype colon = c.spec.indexOf(QLatin1Char(':'));
    const QString scheme = colon < 0 ? c.spec : c.spec.left(colon);
    const QString rest = colon < 0 ? QString() : c.spec.mid(colon + 1);
    if (c.spec.isEmpty()) {
        kind = Pair;
        path = c.left;
    } else if (scheme == QLatin1String("dc1394")) {
        kind = Camera;
        path = rest;
    } else if (scheme == QLatin1String("v4l2")) {
        kind = UsbCamera;
        path = rest;
    } else if (scheme == QLatin1String("dir")) {
        kind = Folder;
        path = rest;
    } else if (scheme == QLatin1String("video")) {
        kind = Video;
        path = rest;
    } else if (scheme == QLatin1String("replay")) {
        kind = Recording;
        path = rest;
    } else if (scheme == QLatin1String("sim")) {
        kind = Simulation;
        path = rest;
    }
    m_kind->setCurrentIndex(m_kind->findData(kind));
    m_path->setText(path);
    m_right->setText(kind == Pair ? c.right : QString());
    m_loop->setChecked(c.loop);
    m_swap->setChecked(c.swapLeftRight);
    m_fps->setValue(std::max(-1.0, c.framesPerSecond));
}

void SourcePanel::setStatus(const SourceStatus &status)
{
    QString color;
    switch (status.state) {
    case SourceState::Streaming: color = QStringLiteral("#2eb45a"); break;
    case SourceState::Searching:
    case SourceState::Reconnecting: color = QStringLiteral("#d89000"); break;
    case SourceState::Failed: color = QStringLiteral("#dc3232"); break;
    case SourceState::Closed: color = palette().color(QPalette::PlaceholderText).name(); break;
    }
    QString text = QStringLiteral("<b style='color:%1'>%2</b>").arg(color, QLatin1String(toString(status.state).data()));
    if (!status.message.empty())
        text += QStringLiteral(": ") + QString::fromStdString(status.message).toHtmlEscaped();
    m_state->setText(text);
}

void SourcePanel::setMessage(const QString &message, bool error)
{
    m_lastMessage = message;
    m_state->setText(error ? QStringLiteral("<b style='color:#dc3232'>%1</b>").arg(message.toHtmlEscaped())
                           : message.toHtmlEscaped());
}

void SourcePanel::setOpening(bool opening)
{
    m_opening = opening;
    m_open->setText(opening ? tr("Cancel opening") : tr("Open source"));
}

void SourcePanel::setPlaying(bool playing)
{
    const QSignalBlocker blocker(m_play);
    m_play->setChecked(playing);
    m_play->setText(playing ? tr("Pause") : tr("Play"));
}

bool SourcePanel::isPlaying() const { return m_play->isChecked(); }

void SourcePanel::setRecording(bool recording)
{
    const QSignalBlocker blocker(m_record);
    m_record->setChecked(recording);
    m_record->setText(recording ? tr("Recording...") : tr("Record"));
}

void SourcePanel::setCurrentSource(const QString &description)
{
    m_current->setText(tr("Now: %1").arg(description.toHtmlEscaped()));
}

} // namespace stereoavoid
