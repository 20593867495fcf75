#include "ui/CalibrationWizard.h"

#include "core/base/QtText.h"
#include "core/calibration/CalibrationWriter.h"
#include "core/io/CalibrationFolder.h"
#include "ui/CalibrationPictures.h"
#include "ui/ImageConversion.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace stereoavoid {

namespace {

constexpr int kThumbnailWidth = 320; // both images side by side
constexpr int kCoverageWidth = 320;
constexpr int kPreviewWidth = 640;
constexpr int kPreviewRowStep = 24; // pixels of the rectified images between drawn rows
constexpr std::chrono::milliseconds kAutoCollectInterval{1500};

QString figuresText(const CalibrationOutcome &o)
{
    const StereoCalibration &c = o.calibration;
    return QStringLiteral("%1 of %2 pairs used (%3)\n"
                          "RMS reprojection error: left %4 px, right %5 px, stereo %6 px\n"
                          "Focal length: left %7 px, right %8 px; rectified %9 px\n"
                          "Baseline: %10 m\n"
                          "Mean |y left - y right| of the corners: %11 px raw, %12 px rectified")
        .arg(o.usedPairs)
        .arg(o.pairs.size())
        .arg(QString::fromStdString(o.stereoMode))
        .arg(o.rmsLeft, 0, 'f', 3)
        .arg(o.rmsRight, 0, 'f', 3)
        .arg(o.rmsStereo, 0, 'f', 3)
        .arg(c.K1(0, 0), 0, 'f', 1)
        .arg(c.K2(0, 0), 0, 'f', 1)
        .arg(c.focalLength(), 0, 'f', 1)
        .arg(o.baselineMetres, 0, 'f', 4)
        .arg(o.meanAbsDyBefore, 0, 'f', 2)
        .arg(o.meanAbsDyAfter, 0, 'f', 3);
}

} // namespace

CalibrationWizard::CalibrationWizard(QWidget *parent) : QDialog(parent)
{
    setWindowTitle(tr("Stereo calibration"));
    setModal(false);
    m_choosers.folder = [](QWidget *p) {
        return QFileDialog::getExistingDirectory(p, tr("Folder of chessboard pairs"));
    };
    m_choosers.saveFile = [](QWidget *p) {
        return QFileDialog::getSaveFileName(p, tr("Save calibration"), QStringLiteral("calibration.yaml"),
                                            tr("OpenCV YAML (*.yaml *.yml)"));
    };
    m_autoTimer.setInterval(kAutoCollectInterval);
    connect(&m_autoTimer, &QTimer::timeout, this, &CalibrationWizard::collectTick);
    buildUi();
    m_session.setBoard(board());
    m_session.setPreview([](const StereoCalibration &calibration, const cv::Mat &left, const cv::Mat &right) {
        return rectifiedPreview(calibration, left, right, kPreviewRowStep);
    });
    connect(&m_session, &CalibrationSession::pairAdded, this, &CalibrationWizard::showAdded);
    connect(&m_session, &CalibrationSession::detectionStarted, this, &CalibrationWizard::showDetecting);
    connect(&m_session, &CalibrationSession::pairDetected, this, &CalibrationWizard::showVerdict);
    connect(&m_session, &CalibrationSession::pairDropped, this, &CalibrationWizard::removeDropped);
    connect(&m_session, &CalibrationSession::calibrationFinished, this, &CalibrationWizard::showCalibration);
    connect(&m_session, &CalibrationSession::outcomeVoided, this, &CalibrationWizard::clearFigures);
    connect(&m_session, &CalibrationSession::cleared, this, [this] {
        m_list->clear();
        updateCoverage();
        updateState();
    });
    updateState();
}

CalibrationWizard::~CalibrationWizard() = default;

void CalibrationWizard::buildUi()
{
    auto *layout = new QVBoxLayout(this);

    auto *boardRow = new QHBoxLayout;
    boardRow->addWidget(new QLabel(tr("Board, inner corners:"), this));
    m_cols = new QSpinBox(this);
    m_cols->setObjectName(QStringLiteral("boardColumns"));
    m_cols->setRange(2, 64);
    m_cols->setValue(9);
    m_cols->setToolTip(tr("Inner corners across (where four squares meet), not squares"));
    boardRow->addWidget(m_cols);
    boardRow->addWidget(new QLabel(QStringLiteral("x"), this));
    m_rows = new QSpinBox(this);
    m_rows->setObjectName(QStringLiteral("boardRows"));
    m_rows->setRange(2, 64);
    m_rows->setValue(6);
    m_rows->setToolTip(tr("Inner corners down"));
    boardRow->addWidget(m_rows);
    boardRow->addSpacing(12);
    boardRow->addWidget(new QLabel(tr("Square:"), this));
    m_square = new QDoubleSpinBox(this);
    m_square->setObjectName(QStringLiteral("squareSize"));
    m_square->setDecimals(4);
    m_square->setRange(0.001, 1.0);
    m_square->setSingleStep(0.001);
    m_square->setValue(0.025);
    m_square->setSuffix(QStringLiteral(" m"));
    boardRow->addWidget(m_square);
    boardRow->addStretch();
    m_chooseFolder = new QPushButton(tr("Choose folder..."), this);
    m_chooseFolder->setObjectName(QStringLiteral("chooseFolder"));
    boardRow->addWidget(m_chooseFolder);
    m_addLive = new QPushButton(tr("Add live pair"), this);
    m_addLive->setObjectName(QStringLiteral("addLivePair"));
    m_addLive->setToolTip(tr("The running source's newest pair, as captured (before rectification)"));
    boardRow->addWidget(m_addLive);
    m_autoCollect = new QCheckBox(tr("Collect while the board moves"), this);
    m_autoCollect->setObjectName(QStringLiteral("autoCollect"));
    m_autoCollect->setToolTip(tr("Takes a live pair every %1 s; keeps it when the board is found in both images "
                                 "and stands elsewhere than in the pairs kept so far")
                                  .arg(double(kAutoCollectInterval.count()) / 1000.0, 0, 'f', 1));
    boardRow->addWidget(m_autoCollect);
    m_clear = new QPushButton(tr("Clear"), this);
    m_clear->setObjectName(QStringLiteral("clearPairs"));
    boardRow->addWidget(m_clear);
    layout->addLayout(boardRow);

    auto *middle = new QHBoxLayout;
    m_list = new QListWidget(this);
    m_list->setObjectName(QStringLiteral("pairList"));
    m_list->setIconSize(QSize(kThumbnailWidth, kThumbnailWidth * 3 / 8));
    m_list->setMinimumWidth(kThumbnailWidth + 200);
    middle->addWidget(m_list, 1);
    auto *coverageColumn = new QVBoxLayout;
    coverageColumn->addWidget(new QLabel(tr("Coverage (accepted corners, left and right):"), this));
    m_coverage = new QLabel(this);
    m_coverage->setObjectName(QStringLiteral("coverageView"));
    m_coverage->setMinimumSize(kCoverageWidth, kCoverageWidth * 3 / 4);
    m_coverage->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    coverageColumn->addWidget(m_coverage);
    coverageColumn->addStretch();
    middle->addLayout(coverageColumn);
    layout->addLayout(middle, 1);

    auto *actionRow = new QHBoxLayout;
    m_calibrate = new QPushButton(tr("Calibrate"), this);
    m_calibrate->setObjectName(QStringLiteral("calibrate"));
    actionRow->addWidget(m_calibrate);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("status"));
    m_status->setWordWrap(true);
    actionRow->addWidget(m_status, 1);
    layout->addLayout(actionRow);

    m_figures = new QLabel(this);
    m_figures->setObjectName(QStringLiteral("figures"));
    m_figures->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_figures);
    m_preview = new QLabel(this);
    m_preview->setObjectName(QStringLiteral("rectifiedPreview"));
    m_preview->setAlignment(Qt::AlignCenter);
    layout->addWidget(m_preview);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    m_save = buttons->addButton(tr("Save..."), QDialogButtonBox::ActionRole);
    m_save->setObjectName(QStringLiteral("save"));
    layout->addWidget(buttons);

    connect(m_chooseFolder, &QPushButton::clicked, this, &CalibrationWizard::chooseFolder);
    connect(m_clear, &QPushButton::clicked, this, &CalibrationWizard::clearPairs);
    connect(m_addLive, &QPushButton::clicked, this, &CalibrationWizard::addLivePair);
    connect(m_autoCollect, &QCheckBox::toggled, this, &CalibrationWizard::setAutoCollect);
    connect(m_calibrate, &QPushButton::clicked, this, &CalibrationWizard::calibrate);
    connect(m_save, &QPushButton::clicked, this, &CalibrationWizard::save);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_cols, &QSpinBox::valueChanged, this, &CalibrationWizard::boardChanged);
    connect(m_rows, &QSpinBox::valueChanged, this, &CalibrationWizard::boardChanged);
    connect(m_square, &QDoubleSpinBox::valueChanged, this, &CalibrationWizard::boardChanged);
}

void CalibrationWizard::setChoosers(Choosers choosers)
{
    if (choosers.folder)
        m_choosers.folder = std::move(choosers.folder);
    if (choosers.saveFile)
        m_choosers.saveFile = std::move(choosers.saveFile);
}

void CalibrationWizard::setLiveSource(LiveSource source)
{
    m_liveSource = std::move(source);
    if (!m_liveSource)
        setAutoCollect(false);
    updateState();
}

void CalibrationWizard::setBoard(const ChessboardSpec &board)
{
    const QSignalBlocker blockCols(m_cols), blockRows(m_rows), blockSquare(m_square);
    m_cols->setValue(board.innerCorners.width);
    m_rows->setValue(board.innerCorners.height);
    m_square->setValue(board.squareMetres);
    boardChanged();
}

ChessboardSpec CalibrationWizard::board() const
{
    return ChessboardSpec{cv::Size(m_cols->value(), m_rows->value()), m_square->value()};
}

void CalibrationWizard::boardChanged()
{
    m_session.setBoard(board());
    updateCoverage();
    updateState();
}

void CalibrationWizard::chooseFolder()
{
    const QString folder = m_choosers.folder ? m_choosers.folder(this) : QString();
    if (!folder.isEmpty())
        loadFolder(folder);
}

bool CalibrationWizard::loadFolder(const QString &folder)
{
    m_lastError.clear();
    if (const auto added = addFolderPairs(m_session, folder.toStdString()); !added) {
        showError(qs(added.error()));
        return false;
    }
    updateState();
    return true;
}

void CalibrationWizard::addPair(const cv::Mat &left, const cv::Mat &right)
{
    m_session.addLiveFrame(LiveFrame{left, right, -1});
    updateState();
}

bool CalibrationWizard::addLivePair()
{
    const auto frame = m_liveSource ? m_liveSource() : std::nullopt;
    if (!frame || frame->left.empty() || frame->right.empty()) {
        showError(m_liveSource ? tr("the source has not delivered a frame yet") : tr("no live source"));
        return false;
    }
    m_lastError.clear();
    m_session.addLiveFrame(*frame);
    updateState();
    return true;
}

void CalibrationWizard::setAutoCollect(bool on)
{
    on = on && m_liveSource;
    if (m_autoCollect->isChecked() != on) {
        const QSignalBlocker block(m_autoCollect);
        m_autoCollect->setChecked(on);
    }
    if (on == m_autoTimer.isActive())
        return;
    if (on) {
        m_autoTimer.start();
        collectTick();
    } else {
        m_autoTimer.stop();
    }
    updateState();
}

void CalibrationWizard::collectTick()
{
    // The source is asked only when the session can take a frame: one at a time.
    if (!m_liveSource || isBusy())
        return;
    if (const auto frame = m_liveSource(); frame && m_session.collect(*frame))
        updateState();
}

void CalibrationWizard::clearPairs()
{
    m_lastError.clear();
    m_session.clear();
}

void CalibrationWizard::showAdded(int index)
{
    m_list->insertItem(index, pairText(m_session.pair(index)));
}

void CalibrationWizard::showDetecting(int index)
{
    QListWidgetItem *item = m_list->item(index);
    item->setText(pairText(m_session.pair(index)));
    item->setIcon({});
}

void CalibrationWizard::showVerdict(int index)
{
    const CalibrationPair &p = m_session.pair(index);
    const PairOutcome &o = *p.outcome;
    QListWidgetItem *item = m_list->item(index);
    // Built here: a thumbnail takes well under a millisecond.
    item->setIcon(QIcon(QPixmap::fromImage(pairThumbnail(p.left, p.right, o, board().innerCorners, kThumbnailWidth))));
    item->setText(pairText(p));
    item->setToolTip(qs(o.left + "\n" + o.right));
    item->setData(Qt::UserRole, o.used);
    item->setForeground(o.used ? palette().color(QPalette::Text) : QColor(200, 40, 40));
    updateCoverage();
    updateState();
    emit pairDetected(index);
}

void CalibrationWizard::removeDropped(int index)
{
    delete m_list->takeItem(index);
    updateState();
}

QString CalibrationWizard::pairText(const CalibrationPair &p) const
{
    const QString name = qs(p.name);
    if (!p.outcome)
        return name + tr(": detecting...");
    const PairOutcome &o = *p.outcome;
    if (!o.used)
        return name + tr(": rejected, %1").arg(qs(o.rejectedBecause));
    QString text = name + tr(": accepted");
    if (o.reordered)
        text += tr(" (right corners reversed to match)");
    if (std::isfinite(o.rmsLeft))
        text += tr("\nRMS %1 / %2 px").arg(o.rmsLeft, 0, 'f', 3).arg(o.rmsRight, 0, 'f', 3);
    return text;
}

void CalibrationWizard::calibrate()
{
    if (isBusy() || pairCount() == 0)
        return;
    setAutoCollect(false); // the operator has what they wanted; new views would void the result
    m_session.calibrate();
    m_lastError.clear();
    m_status->setText(tr("Calibrating from %1 pairs...").arg(acceptedCount()));
    updateState();
}

void CalibrationWizard::showCalibration(bool succeeded)
{
    if (!succeeded) {
        showError(qs(m_session.calibrationError()));
        updateState();
        emit calibrationFinished(false);
        return;
    }
    const CalibrationOutcome &o = *m_session.outcome();
    for (int i = 0; i < pairCount(); ++i) {
        const CalibrationPair &p = m_session.pair(i);
        if (!p.outcome)
            continue;
        m_list->item(i)->setText(pairText(p));
        m_list->item(i)->setData(Qt::UserRole, p.outcome->used);
    }
    m_figures->setText(figuresText(o));
    const QPixmap preview = QPixmap::fromImage(toQImage(m_session.preview()));
    m_preview->setPixmap(preview.isNull() ? preview : preview.scaledToWidth(kPreviewWidth, Qt::SmoothTransformation));
    m_status->setText(tr("Calibrated: stereo RMS %1 px, baseline %2 m").arg(o.rmsStereo, 0, 'f', 3)
                          .arg(o.baselineMetres, 0, 'f', 4));
    updateCoverage();
    updateState();
    emit calibrationFinished(true);
    emit calibrationReady(o.calibration, QString());
}

void CalibrationWizard::save()
{
    if (!outcome())
        return;
    const QString path = m_choosers.saveFile ? m_choosers.saveFile(this) : QString();
    if (!path.isEmpty())
        saveTo(path);
}

bool CalibrationWizard::saveTo(const QString &path)
{
    if (!outcome()) {
        showError(tr("nothing to save: calibrate first"));
        return false;
    }
    StereoCalibration calibration = outcome()->calibration;
    calibration.source = path.toStdString();
    const auto written = writeCalibration(calibration, path.toStdString());
    if (!written) {
        showError(qs(written.error()));
        return false;
    }
    m_lastError.clear();
    m_status->setText(tr("Saved to %1").arg(path));
    emit calibrationReady(calibration, path);
    return true;
}

void CalibrationWizard::clearFigures()
{
    m_figures->clear();
    m_preview->clear();
}

void CalibrationWizard::updateCoverage()
{
    const BoardCoverage coverage = m_session.coverage();
    const QImage picture = coveragePicture(coverage);
    if (picture.isNull()) {
        m_coverage->setText(tr("No accepted pair yet"));
        m_coverage->setToolTip({});
        return;
    }
    m_coverage->setPixmap(QPixmap::fromImage(picture).scaledToWidth(kCoverageWidth, Qt::SmoothTransformation));
    m_coverage->setToolTip(tr("Boards cover %1 % of the left image and %2 % of the right")
                               .arg(100.0 * coverage.leftShare, 0, 'f', 0)
                               .arg(100.0 * coverage.rightShare, 0, 'f', 0));
}

void CalibrationWizard::updateState()
{
    const bool busy = isBusy();
    const bool calibrating = m_session.isCalibrating();
    m_calibrate->setEnabled(!busy && pairCount() > 0);
    m_chooseFolder->setEnabled(!calibrating);
    m_addLive->setEnabled(m_liveSource && !calibrating);
    m_autoCollect->setEnabled(static_cast<bool>(m_liveSource));
    m_save->setEnabled(!busy && outcome().has_value());
    if (!m_lastError.isEmpty() || calibrating || outcome())
        return; // the status shows that
    QString text;
    if (pairCount() == 0)
        text = m_liveSource ? tr("Choose a folder of chessboard pairs, or add pairs from the live source.")
                            : tr("Choose a folder of chessboard pairs.");
    else if (m_session.pendingDetections() > 0)
        text = tr("Detecting corners: %1 of %2 pairs left...").arg(m_session.pendingDetections()).arg(pairCount());
    else
        text = tr("%1 pairs, %2 accepted").arg(pairCount()).arg(acceptedCount());
    if (isAutoCollecting())
        text += tr("\nCollecting: move the board across the whole image, near and far, tilted.");
    if (const int dropped = autoSkipped(); dropped > 0) {
        const QString why = qs(m_session.lastDropReason());
        text += dropped == 1 ? tr("\n1 collected frame dropped: %1").arg(why)
                             : tr("\n%1 collected frames dropped; the last: %2").arg(dropped).arg(why);
    }
    m_status->setText(text);
}

void CalibrationWizard::showError(const QString &message)
{
    m_lastError = message;
    m_status->setText(message);
}

} // namespace stereoavoid
