#include "ui/CalibrationWizard.h"

#include "core/calibration/CalibrationReader.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/Rectifier.h"
#include "core/io/StereoPairListing.h"
#include "ui/ImageConversion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace stereoavoid {

namespace {

constexpr int kThumbnailWidth = 320; // both images side by side
constexpr int kCoverageWidth = 320;
constexpr int kPreviewWidth = 640;
constexpr int kPreviewRowStep = 24; // pixels of the rectified images between drawn rows
constexpr std::chrono::milliseconds kAutoCollectInterval{1500};
// A collected board whose corners lie this close (mean, as a share of the image width) to a kept
// pair's adds nothing: the operator has not moved it.
constexpr double kSameViewShare = 0.03;

// The pair side by side, scaled down, with the board's corners drawn (OpenCV's colours for a
// found board; red circles for corners found without a match).
QImage thumbnail(const cv::Mat &left, const cv::Mat &right, const PairOutcome &p, cv::Size board)
{
    if (left.empty() || right.empty() || left.size() != right.size())
        return {};
    const double scale = double(kThumbnailWidth) / (2.0 * left.cols);
    const auto small = [&](const cv::Mat &image, const std::vector<cv::Point2f> &corners, bool found) {
        cv::Mat out;
        cv::resize(image, out, cv::Size(), scale, scale, cv::INTER_AREA);
        if (out.channels() == 1)
            cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
        else if (out.channels() == 4)
            cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
        if (!corners.empty()) {
            std::vector<cv::Point2f> scaled;
            for (const cv::Point2f &c : corners)
                scaled.emplace_back(float(c.x * scale), float(c.y * scale));
            cv::drawChessboardCorners(out, board, scaled, found);
        }
        return out;
    };
    cv::Mat both;
    cv::hconcat(small(left, p.leftCorners, p.used), small(right, p.rightCorners, p.used), both);
    return toQImage(both);
}

// The rectified pair side by side with rows drawn across both: matching points lie on one row.
QImage rectifiedPreview(const StereoCalibration &calibration, const cv::Mat &left, const cv::Mat &right)
{
    Rectifier rectifier;
    rectifier.setCalibration(calibration);
    cv::Mat l, r;
    if (left.empty() || !rectifier.rectify(left, right, l, r))
        return {};
    cv::Mat both;
    cv::hconcat(l, r, both);
    if (both.channels() == 1)
        cv::cvtColor(both, both, cv::COLOR_GRAY2BGR);
    for (int y = kPreviewRowStep / 2; y < both.rows; y += kPreviewRowStep)
        cv::line(both, cv::Point(0, y), cv::Point(both.cols - 1, y), cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    return toQImage(both);
}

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

struct CalibrationWizard::Pair {
    quint64 id = 0; // stable while pairs before it are removed
    bool automatic = false; // collected automatically: dropped when it adds nothing
    QString name;
    QString leftPath; // empty for a live pair
    QString rightPath;
    cv::Mat left; // empty until read
    cv::Mat right;
    std::optional<PairOutcome> outcome; // empty until detected
    QListWidgetItem *item = nullptr;
};

// One worker thread running jobs in order: detections, then a calibration. Jobs check the
// generation they were queued for and give up when it is stale.
class CalibrationWizard::Jobs
{
public:
    Jobs() : m_thread([this] { run(); }) {}

    ~Jobs()
    {
        {
            std::lock_guard lock(m_mutex);
            m_stop = true;
            m_queue.clear();
        }
        m_wake.notify_one();
        // Bounded: a detection takes well under a second, a calibration a few seconds at most.
        m_thread.join();
    }

    void post(std::function<void()> job)
    {
        {
            std::lock_guard lock(m_mutex);
            m_queue.push_back(std::move(job));
        }
        m_wake.notify_one();
    }

private:
    void run()
    {
        for (;;) {
            std::function<void()> job;
            {
                std::unique_lock lock(m_mutex);
                m_wake.wait(lock, [this] { return m_stop || !m_queue.empty(); });
                if (m_stop)
                    return;
                job = std::move(m_queue.front());
                m_queue.pop_front();
            }
            job();
        }
    }

    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::deque<std::function<void()>> m_queue;
    bool m_stop = false;
    std::thread m_thread; // last: starts once the rest is built
};

CalibrationWizard::CalibrationWizard(QWidget *parent)
    : QDialog(parent), m_generation(std::make_shared<std::atomic<quint64>>(0)), m_jobs(std::make_unique<Jobs>())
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
    updateState();
}

CalibrationWizard::~CalibrationWizard()
{
    // Stop the worker before the pairs and widgets it reports to go away.
    m_generation->fetch_add(1);
    m_jobs.reset();
}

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
    connect(m_square, &QDoubleSpinBox::valueChanged, this, [this] {
        invalidateOutcome();
        updateState();
    });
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
    const QSignalBlocker blockCols(m_cols), blockRows(m_rows);
    m_cols->setValue(board.innerCorners.width);
    m_rows->setValue(board.innerCorners.height);
    m_square->setValue(board.squareMetres);
    boardChanged();
}

ChessboardSpec CalibrationWizard::board() const
{
    return ChessboardSpec{cv::Size(m_cols->value(), m_rows->value()), m_square->value()};
}

int CalibrationWizard::pairCount() const
{
    return static_cast<int>(m_pairs.size());
}

int CalibrationWizard::acceptedCount() const
{
    int accepted = 0;
    for (const Pair &p : m_pairs)
        accepted += p.outcome && p.outcome->used ? 1 : 0;
    return accepted;
}

void CalibrationWizard::chooseFolder()
{
    const QString folder = m_choosers.folder ? m_choosers.folder(this) : QString();
    if (!folder.isEmpty())
        loadFolder(folder);
}

bool CalibrationWizard::loadFolder(const QString &folder)
{
    const auto files = listStereoPairs(folder.toStdString());
    if (!files) {
        showError(QString::fromStdString(files.error()));
        return false;
    }
    if (files->empty()) {
        showError(tr("%1: no stereo pairs (NAME_left/NAME_right, leftNN/rightNN, left/ + right/)").arg(folder));
        return false;
    }
    m_lastError.clear();
    for (const StereoPairFiles &f : *files) {
        Pair p;
        p.id = m_nextPairId++;
        p.name = QString::fromStdString(f.name);
        p.leftPath = QString::fromStdString(f.left);
        p.rightPath = QString::fromStdString(f.right);
        p.item = new QListWidgetItem(p.name + tr(": detecting..."), m_list);
        m_pairs.push_back(std::move(p));
        queueDetection(pairCount() - 1);
    }
    invalidateOutcome();
    updateState();
    return true;
}

void CalibrationWizard::addPair(const cv::Mat &left, const cv::Mat &right)
{
    addLiveFrame(LiveFrame{left, right, -1}, false);
}

bool CalibrationWizard::addLivePair()
{
    const auto frame = m_liveSource ? m_liveSource() : std::nullopt;
    if (!frame || frame->left.empty() || frame->right.empty()) {
        showError(m_liveSource ? tr("the source has not delivered a frame yet") : tr("no live source"));
        return false;
    }
    m_lastError.clear();
    addLiveFrame(*frame, false);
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
    // One frame at a time: the next waits until this one is detected, and nothing is added
    // while a calibration runs.
    if (!m_liveSource || isBusy())
        return;
    const auto frame = m_liveSource();
    if (!frame || frame->left.empty() || frame->sequence == m_lastLiveSequence)
        return; // nothing new (paused, or the source is slower than the interval)
    addLiveFrame(*frame, true);
}

void CalibrationWizard::addLiveFrame(const LiveFrame &frame, bool automatic)
{
    m_lastLiveSequence = frame.sequence;
    Pair p;
    p.id = m_nextPairId++;
    p.automatic = automatic;
    p.name = frame.sequence >= 0 ? tr("live %1 (frame %2)").arg(++m_liveCount).arg(frame.sequence)
                                 : tr("live %1").arg(++m_liveCount);
    // Copies: the pair must not change under the detection.
    p.left = frame.left.clone();
    p.right = frame.right.clone();
    p.item = new QListWidgetItem(p.name + tr(": detecting..."), m_list);
    m_pairs.push_back(std::move(p));
    queueDetection(pairCount() - 1);
    if (!automatic)
        invalidateOutcome(); // a collected frame only once it is kept
    updateState();
}

int CalibrationWizard::indexOf(quint64 id) const
{
    for (int i = 0; i < pairCount(); ++i) {
        if (m_pairs[static_cast<std::size_t>(i)].id == id)
            return i;
    }
    return -1;
}

int CalibrationWizard::sameViewAs(int index) const
{
    const Pair &p = m_pairs[static_cast<std::size_t>(index)];
    const std::vector<cv::Point2f> &corners = p.outcome->leftCorners;
    const double limit = kSameViewShare * p.outcome->imageSize.width;
    for (int i = 0; i < pairCount(); ++i) {
        const Pair &other = m_pairs[static_cast<std::size_t>(i)];
        if (i == index || !other.outcome || !other.outcome->used || other.outcome->leftCorners.size() != corners.size())
            continue;
        double sum = 0.0;
        for (std::size_t k = 0; k < corners.size(); ++k)
            sum += cv::norm(corners[k] - other.outcome->leftCorners[k]);
        if (!corners.empty() && sum / double(corners.size()) < limit)
            return i;
    }
    return -1;
}

void CalibrationWizard::removePair(int index)
{
    delete m_pairs[static_cast<std::size_t>(index)].item;
    m_pairs.erase(m_pairs.begin() + index);
}

void CalibrationWizard::clearPairs()
{
    m_generation->fetch_add(1);
    m_autoSkipped = 0;
    m_pairs.clear();
    m_list->clear();
    m_pendingDetections = 0;
    m_liveCount = 0;
    m_lastError.clear();
    invalidateOutcome();
    updateCoverage();
    updateState();
}

void CalibrationWizard::queueDetection(int index)
{
    Pair &p = m_pairs[static_cast<std::size_t>(index)];
    p.outcome.reset();
    p.item->setText(p.name + tr(": detecting..."));
    p.item->setIcon({});
    ++m_pendingDetections;
    const quint64 generation = m_generation->load();
    const cv::Size board(m_cols->value(), m_rows->value());
    m_jobs->post([this, id = p.id, generation, board, name = p.name.toStdString(), leftPath = p.leftPath.toStdString(),
                  rightPath = p.rightPath.toStdString(), left = p.left, right = p.right,
                  current = m_generation]() mutable {
        if (current->load() != generation)
            return;
        PairOutcome outcome;
        if (left.empty() && !leftPath.empty()) {
            auto l = readImage(leftPath);
            auto r = l ? readImage(rightPath) : std::expected<cv::Mat, std::string>();
            if (l && r) {
                left = *l;
                right = *r;
            } else {
                outcome.rejectedBecause = !l ? l.error() : r.error();
            }
        }
        if (outcome.rejectedBecause.empty())
            outcome = detectChessboardPair(left, right, board, name);
        outcome.name = name;
        outcome.left = leftPath;
        outcome.right = rightPath;
        QImage thumb = thumbnail(left, right, outcome, board);
        QMetaObject::invokeMethod(
            this,
            [this, id, generation, left, right, outcome = std::move(outcome), thumb = std::move(thumb)]() mutable {
                detected(id, generation, left, right, std::move(outcome), std::move(thumb));
            },
            Qt::QueuedConnection);
    });
}

void CalibrationWizard::detected(quint64 id, quint64 generation, cv::Mat left, cv::Mat right, PairOutcome outcome,
                                 QImage thumbnailImage)
{
    const int index = indexOf(id);
    if (generation != m_generation->load() || index < 0)
        return; // the pairs or the board changed meanwhile
    --m_pendingDetections;
    Pair &p = m_pairs[static_cast<std::size_t>(index)];
    p.left = std::move(left);
    p.right = std::move(right);
    p.outcome = std::move(outcome);
    if (p.automatic && (!p.outcome->used || sameViewAs(index) >= 0)) {
        ++m_autoSkipped;
        m_lastSkipReason = p.outcome->used ? tr("%1, the board stands where a kept pair has it").arg(p.name)
                                           : tr("%1, %2").arg(p.name, QString::fromStdString(p.outcome->rejectedBecause));
        removePair(index);
        updateState();
        return;
    }
    if (p.automatic)
        invalidateOutcome();
    p.item->setIcon(QIcon(QPixmap::fromImage(thumbnailImage)));
    p.item->setText(pairText(p));
    p.item->setToolTip(QString::fromStdString(p.outcome->left + "\n" + p.outcome->right));
    p.item->setData(Qt::UserRole, p.outcome->used);
    p.item->setForeground(p.outcome->used ? palette().color(QPalette::Text) : QColor(200, 40, 40));
    updateCoverage();
    updateState();
    emit pairDetected(index);
}

QString CalibrationWizard::pairText(const Pair &p) const
{
    if (!p.outcome)
        return p.name + tr(": detecting...");
    const PairOutcome &o = *p.outcome;
    if (!o.used)
        return p.name + tr(": rejected, %1").arg(QString::fromStdString(o.rejectedBecause));
    QString text = p.name + tr(": accepted");
    if (o.reordered)
        text += tr(" (right corners reversed to match)");
    if (std::isfinite(o.rmsLeft))
        text += tr("\nRMS %1 / %2 px").arg(o.rmsLeft, 0, 'f', 3).arg(o.rmsRight, 0, 'f', 3);
    return text;
}

void CalibrationWizard::boardChanged()
{
    m_generation->fetch_add(1);
    m_pendingDetections = 0;
    invalidateOutcome();
    for (int i = 0; i < pairCount(); ++i)
        queueDetection(i);
    updateCoverage();
    updateState();
}

void CalibrationWizard::calibrate()
{
    if (isBusy() || m_pairs.empty())
        return;
    setAutoCollect(false); // the operator has what they wanted; new views would void the result
    std::vector<PairOutcome> detections;
    std::vector<cv::Mat> sample; // for advice on the board size
    cv::Mat previewLeft, previewRight;
    for (const Pair &p : m_pairs) {
        if (!p.outcome)
            continue;
        detections.push_back(*p.outcome);
        if (sample.size() < 4 && !p.left.empty())
            sample.push_back(p.left);
        if (previewLeft.empty() && p.outcome->used) {
            previewLeft = p.left;
            previewRight = p.right;
        }
    }
    m_calibrating = true;
    m_lastError.clear();
    m_status->setText(tr("Calibrating from %1 pairs...").arg(acceptedCount()));
    updateState();
    const quint64 generation = m_generation->load();
    m_jobs->post([this, generation, detections = std::move(detections), sample = std::move(sample), spec = board(),
                  previewLeft, previewRight, current = m_generation]() mutable {
        if (current->load() != generation)
            return;
        std::expected<CalibrationOutcome, std::string> result;
        const bool anyBoard = std::any_of(detections.begin(), detections.end(), [](const PairOutcome &p) {
            return !p.leftCorners.empty() || !p.rightCorners.empty();
        });
        if (!anyBoard) {
            std::string message = "no chessboard of " + std::to_string(spec.innerCorners.width) + "x"
                + std::to_string(spec.innerCorners.height) + " inner corners was found in any of the "
                + std::to_string(detections.size()) + " pairs";
            const std::string advice = boardSizeAdvice(sample, spec.innerCorners);
            result = std::unexpected(advice.empty() ? message : message + "; " + advice);
        } else {
            result = calibrateDetectedPairs(std::move(detections), spec);
        }
        QImage preview;
        if (result)
            preview = rectifiedPreview(result->calibration, previewLeft, previewRight);
        QMetaObject::invokeMethod(
            this,
            [this, generation, result = std::move(result), preview = std::move(preview)]() mutable {
                calibrated(generation, std::move(result), std::move(preview));
            },
            Qt::QueuedConnection);
    });
}

void CalibrationWizard::calibrated(quint64 generation, std::expected<CalibrationOutcome, std::string> result,
                                   QImage preview)
{
    if (generation != m_generation->load())
        return;
    m_calibrating = false;
    if (!result) {
        showError(QString::fromStdString(result.error()));
        updateState();
        emit calibrationFinished(false);
        return;
    }
    m_outcome = std::move(*result);
    // The calibration's verdicts (and per-pair errors) replace the detection's.
    std::size_t next = 0;
    for (Pair &p : m_pairs) {
        if (!p.outcome || next >= m_outcome->pairs.size())
            continue;
        p.outcome = m_outcome->pairs[next++];
        p.item->setText(pairText(p));
        p.item->setData(Qt::UserRole, p.outcome->used);
    }
    m_figures->setText(figuresText(*m_outcome));
    const QPixmap pixmap = QPixmap::fromImage(preview);
    m_preview->setPixmap(pixmap.isNull() ? pixmap : pixmap.scaledToWidth(kPreviewWidth, Qt::SmoothTransformation));
    m_status->setText(tr("Calibrated: stereo RMS %1 px, baseline %2 m").arg(m_outcome->rmsStereo, 0, 'f', 3)
                          .arg(m_outcome->baselineMetres, 0, 'f', 4));
    updateCoverage();
    updateState();
    emit calibrationFinished(true);
    emit calibrationReady(m_outcome->calibration, QString());
}

void CalibrationWizard::save()
{
    if (!m_outcome)
        return;
    const QString path = m_choosers.saveFile ? m_choosers.saveFile(this) : QString();
    if (!path.isEmpty())
        saveTo(path);
}

bool CalibrationWizard::saveTo(const QString &path)
{
    if (!m_outcome) {
        showError(tr("nothing to save: calibrate first"));
        return false;
    }
    StereoCalibration calibration = m_outcome->calibration;
    calibration.source = path.toStdString();
    const auto written = writeCalibration(calibration, path.toStdString());
    if (!written) {
        showError(QString::fromStdString(written.error()));
        return false;
    }
    m_lastError.clear();
    m_status->setText(tr("Saved to %1").arg(path));
    emit calibrationReady(calibration, path);
    return true;
}

void CalibrationWizard::invalidateOutcome()
{
    if (m_calibrating) {
        // The running calibration is for other pairs: drop its result when it comes.
        m_generation->fetch_add(1);
        m_calibrating = false;
        // Detections queued under the old generation would be dropped too: queue them again.
        m_pendingDetections = 0;
        for (int i = 0; i < pairCount(); ++i) {
            if (!m_pairs[static_cast<std::size_t>(i)].outcome)
                queueDetection(i);
        }
    }
    m_outcome.reset();
    m_figures->clear();
    m_preview->clear();
}

void CalibrationWizard::updateCoverage()
{
    ImageSize size;
    for (const Pair &p : m_pairs) {
        if (p.outcome && p.outcome->used) {
            size = p.outcome->imageSize;
            break;
        }
    }
    if (size.width <= 0) {
        m_coverage->setText(tr("No accepted pair yet"));
        return;
    }
    // Board outlines filled faintly, corners as dots: gaps show where the image lacks views (the
    // edges and corners matter most for the distortion).
    QImage image(size.width, size.height, QImage::Format_RGB32);
    image.fill(QColor(30, 30, 30));
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    const cv::Size grid(m_cols->value(), m_rows->value());
    const auto drawBoard = [&](const std::vector<cv::Point2f> &corners, QColor colour) {
        if (corners.size() != static_cast<std::size_t>(grid.area()))
            return;
        const std::size_t w = static_cast<std::size_t>(grid.width);
        const std::size_t n = corners.size();
        const cv::Point2f outline[] = {corners[0], corners[w - 1], corners[n - 1], corners[n - w]};
        QPainterPath path;
        path.moveTo(outline[0].x, outline[0].y);
        for (int k = 1; k < 4; ++k)
            path.lineTo(outline[k].x, outline[k].y);
        path.closeSubpath();
        QColor fill = colour;
        fill.setAlpha(40);
        painter.fillPath(path, fill);
        painter.setPen(Qt::NoPen);
        painter.setBrush(colour);
        for (const cv::Point2f &c : corners)
            painter.drawEllipse(QPointF(c.x, c.y), 2.5, 2.5);
    };
    for (const Pair &p : m_pairs) {
        if (!p.outcome || !p.outcome->used || !(p.outcome->imageSize == size))
            continue;
        drawBoard(p.outcome->leftCorners, QColor(80, 200, 255));
        drawBoard(p.outcome->rightCorners, QColor(255, 170, 60));
    }
    painter.end();
    m_coverage->setPixmap(QPixmap::fromImage(image).scaledToWidth(kCoverageWidth, Qt::SmoothTransformation));
}

void CalibrationWizard::updateState()
{
    const bool busy = isBusy();
    m_calibrate->setEnabled(!busy && !m_pairs.empty());
    m_chooseFolder->setEnabled(!m_calibrating);
    m_addLive->setEnabled(m_liveSource && !m_calibrating);
    m_autoCollect->setEnabled(static_cast<bool>(m_liveSource));
    m_save->setEnabled(!busy && m_outcome.has_value());
    if (!m_lastError.isEmpty() || m_calibrating || m_outcome)
        return; // the status shows that
    QString text;
    if (m_pairs.empty())
        text = m_liveSource ? tr("Choose a folder of chessboard pairs, or add pairs from the live source.")
                            : tr("Choose a folder of chessboard pairs.");
    else if (m_pendingDetections > 0)
        text = tr("Detecting corners: %1 of %2 pairs left...").arg(m_pendingDetections).arg(pairCount());
    else
        text = tr("%1 pairs, %2 accepted").arg(pairCount()).arg(acceptedCount());
    if (isAutoCollecting())
        text += tr("\nCollecting: move the board across the whole image, near and far, tilted.");
    if (m_autoSkipped > 0)
        text += m_autoSkipped == 1 ? tr("\n1 collected frame dropped: %1").arg(m_lastSkipReason)
                                   : tr("\n%1 collected frames dropped; the last: %2").arg(m_autoSkipped).arg(m_lastSkipReason);
    m_status->setText(text);
}

void CalibrationWizard::showError(const QString &message)
{
    m_lastError = message;
    m_status->setText(message);
}

} // namespace stereoavoid
