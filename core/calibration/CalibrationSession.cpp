#include "core/calibration/CalibrationSession.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace stereoavoid {

bool sameView(const PairOutcome &a, const PairOutcome &b)
{
    const std::vector<cv::Point2f> &corners = a.leftCorners;
    if (corners.empty() || b.leftCorners.size() != corners.size())
        return false;
    double sum = 0.0;
    for (std::size_t k = 0; k < corners.size(); ++k)
        sum += cv::norm(corners[k] - b.leftCorners[k]);
    return sum / double(corners.size()) < kSameViewShare * a.imageSize.width;
}

// One thread running jobs in order: detections, then a calibration. Jobs check the generation
// they were queued for and give up when it is stale.
class CalibrationSession::Worker
{
public:
    Worker() : m_thread([this] { run(); }) {}

    ~Worker()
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

CalibrationSession::CalibrationSession(QObject *parent) : QObject(parent), m_worker(std::make_unique<Worker>()) {}

CalibrationSession::~CalibrationSession()
{
    // Stop the worker before the pairs it reports on go away; results it posted are dropped
    // with this object.
    m_generation.fetch_add(1);
    m_worker.reset();
}

void CalibrationSession::setBoard(const ChessboardSpec &board)
{
    const bool corners = board.innerCorners != m_board.innerCorners;
    if (!corners && board.squareMetres == m_board.squareMetres)
        return;
    m_board = board;
    voidOutcome();
    if (!corners)
        return;
    m_generation.fetch_add(1);
    m_pendingDetections = 0;
    for (int i = 0; i < pairCount(); ++i)
        queueDetection(i);
}

const CalibrationPair &CalibrationSession::pair(int index) const
{
    return m_pairs.at(static_cast<std::size_t>(index));
}

void CalibrationSession::addFiles(const std::string &name, const std::string &leftPath, const std::string &rightPath,
                                  CalibrationImageReader read)
{
    CalibrationPair p;
    p.name = name;
    p.leftPath = leftPath;
    p.rightPath = rightPath;
    p.read = std::move(read);
    voidOutcome();
    add(std::move(p));
}

void CalibrationSession::addLiveFrame(const LiveStereoFrame &frame)
{
    voidOutcome();
    m_lastLiveSequence = frame.sequence;
    CalibrationPair p;
    ++m_liveCount;
    p.name = "live " + std::to_string(m_liveCount);
    if (frame.sequence >= 0)
        p.name += " (frame " + std::to_string(frame.sequence) + ")";
    // Copies: the source may reuse its buffers under the detection.
    p.left = frame.left.clone();
    p.right = frame.right.clone();
    add(std::move(p));
}

bool CalibrationSession::collect(const LiveStereoFrame &frame)
{
    // One frame at a time: the next waits until this one is detected, and nothing is added
    // while a calibration runs.
    if (isBusy() || frame.left.empty() || frame.sequence == m_lastLiveSequence)
        return false; // nothing new (paused, or the source is slower than the collection)
    m_lastLiveSequence = frame.sequence;
    CalibrationPair p;
    p.automatic = true; // the calibration stands until the frame is kept
    p.name = "live " + std::to_string(++m_liveCount) + " (frame " + std::to_string(frame.sequence) + ")";
    p.left = frame.left.clone();
    p.right = frame.right.clone();
    add(std::move(p));
    return true;
}

void CalibrationSession::add(CalibrationPair pair)
{
    pair.id = m_nextPairId++;
    m_pairs.push_back(std::move(pair));
    emit pairAdded(pairCount() - 1);
    queueDetection(pairCount() - 1);
}

void CalibrationSession::clear()
{
    m_generation.fetch_add(1);
    m_dropped = 0;
    m_lastDropReason.clear();
    m_pairs.clear();
    m_pendingDetections = 0;
    m_liveCount = 0;
    voidOutcome();
    emit cleared();
}

int CalibrationSession::acceptedCount() const
{
    return static_cast<int>(
        std::ranges::count_if(m_pairs, [](const CalibrationPair &p) { return p.outcome && p.outcome->used; }));
}

int CalibrationSession::sameViewAs(int index) const
{
    const CalibrationPair &p = pair(index);
    if (!p.outcome)
        return -1;
    for (int i = 0; i < pairCount(); ++i) {
        const CalibrationPair &other = m_pairs[static_cast<std::size_t>(i)];
        if (i != index && other.outcome && other.outcome->used && sameView(*p.outcome, *other.outcome))
            return i;
    }
    return -1;
}

BoardCoverage CalibrationSession::coverage() const
{
    std::vector<PairOutcome> used;
    for (const CalibrationPair &p : m_pairs) {
        if (p.outcome && p.outcome->used)
            used.push_back(*p.outcome);
    }
    return boardCoverage(used, m_board.innerCorners);
}

int CalibrationSession::indexOf(quint64 id) const
{
    const auto found = std::ranges::find(m_pairs, id, &CalibrationPair::id);
    return found == m_pairs.end() ? -1 : static_cast<int>(found - m_pairs.begin());
}

void CalibrationSession::queueDetection(int index)
{
    CalibrationPair &p = m_pairs[static_cast<std::size_t>(index)];
    p.outcome.reset();
    ++m_pendingDetections;
    emit detectionStarted(index);
    const quint64 generation = m_generation.load();
    m_worker->post([this, id = p.id, generation, corners = m_board.innerCorners, name = p.name, leftPath = p.leftPath,
                    rightPath = p.rightPath, read = p.read, left = p.left, right = p.right]() mutable {
        if (m_generation.load() != generation)
            return;
        PairOutcome outcome;
        if (left.empty() && read) {
            auto l = read(leftPath);
            auto r = l ? read(rightPath) : std::expected<cv::Mat, std::string>();
            if (l && r) {
                left = std::move(*l);
                right = std::move(*r);
            } else {
                outcome.rejectedBecause = !l ? l.error() : r.error();
            }
        }
        if (outcome.rejectedBecause.empty())
            outcome = detectChessboardPair(left, right, corners, name);
        outcome.name = name;
        outcome.left = leftPath;
        outcome.right = rightPath;
        QMetaObject::invokeMethod(
            this,
            [this, id, generation, left, right, outcome = std::move(outcome)]() mutable {
                detected(id, generation, left, right, std::move(outcome));
            },
            Qt::QueuedConnection);
    });
}

void CalibrationSession::detected(quint64 id, quint64 generation, cv::Mat left, cv::Mat right, PairOutcome outcome)
{
    const int index = indexOf(id);
    if (generation != m_generation.load() || index < 0)
        return; // the pairs or the board changed meanwhile
    --m_pendingDetections;
    CalibrationPair &p = m_pairs[static_cast<std::size_t>(index)];
    p.left = std::move(left);
    p.right = std::move(right);
    p.outcome = std::move(outcome);
    if (p.automatic) {
        const bool sameAsKept = p.outcome->used && sameViewAs(index) >= 0;
        if (!p.outcome->used || sameAsKept) {
            ++m_dropped;
            m_lastDropReason = p.name + ", "
                + (sameAsKept ? std::string("the board stands where a kept pair has it") : p.outcome->rejectedBecause);
            m_pairs.erase(m_pairs.begin() + index);
            emit pairDropped(index);
            return;
        }
        voidOutcome(); // a kept view: the calibration is for fewer pairs
    }
    emit pairDetected(index);
}

bool CalibrationSession::calibrate()
{
    if (isBusy() || m_pairs.empty())
        return false;
    std::vector<PairOutcome> detections;
    std::vector<cv::Mat> sample; // for advice on the board size
    cv::Mat previewLeft, previewRight;
    for (const CalibrationPair &p : m_pairs) {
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
    m_calibrationError.clear();
    const quint64 generation = m_generation.load();
    m_worker->post([this, generation, detections = std::move(detections), sample = std::move(sample),
                    board = m_board, previewLeft, previewRight, makePreview = m_makePreview]() mutable {
        if (m_generation.load() != generation)
            return;
        auto result = calibrateDetections(std::move(detections), board, sample);
        cv::Mat preview;
        if (result && makePreview)
            preview = makePreview(result->calibration, previewLeft, previewRight);
        QMetaObject::invokeMethod(
            this,
            [this, generation, result = std::move(result), preview]() mutable {
                calibrated(generation, std::move(result), preview);
            },
            Qt::QueuedConnection);
    });
    return true;
}

void CalibrationSession::calibrated(quint64 generation, std::expected<CalibrationOutcome, std::string> result,
                                    cv::Mat preview)
{
    if (generation != m_generation.load())
        return;
    m_calibrating = false;
    if (!result) {
        m_calibrationError = result.error();
        emit calibrationFinished(false);
        return;
    }
    m_outcome = std::move(*result);
    m_preview = std::move(preview);
    // The calibration's verdicts (and per-pair errors) replace the detection's.
    std::size_t next = 0;
    for (CalibrationPair &p : m_pairs) {
        if (p.outcome && next < m_outcome->pairs.size())
            p.outcome = m_outcome->pairs[next++];
    }
    emit calibrationFinished(true);
}

void CalibrationSession::voidOutcome()
{
    if (m_calibrating) {
        // The running calibration is for other pairs: drop its result when it comes.
        m_generation.fetch_add(1);
        m_calibrating = false;
        // Detections queued under the old generation would be dropped too: queue them again.
        m_pendingDetections = 0;
        for (int i = 0; i < pairCount(); ++i) {
            if (!m_pairs[static_cast<std::size_t>(i)].outcome)
                queueDetection(i);
        }
    }
    m_outcome.reset();
    m_preview = cv::Mat();
    emit outcomeVoided();
}

} // namespace stereoavoid
