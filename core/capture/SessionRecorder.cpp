#include "core/capture/SessionRecorder.h"

#include "core/calibration/CalibrationWriter.h"
#include "core/settings/SettingsJson.h"
#include "core/base/FileWrite.h"
#include "core/base/Version.h"

#include <QDateTime>
#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <utility>
#include <vector>

namespace stereoavoid {

namespace {

// Recordings are large: when a write fails, a full disk is the likely reason.
std::expected<void, std::string> writeWhole(const QString &path, QByteArrayView bytes)
{
    if (auto written = writeWholeFile(path, bytes); !written)
        return std::unexpected(path.toStdString() + ": cannot be written (" + written.error().reason
                               + "; is the disk full?)");
    return {};
}

std::expected<void, std::string> writePng(const QString &path, const cv::Mat &image)
{
    std::vector<uchar> bytes;
    if (!cv::imencode(".png", image, bytes))
        return std::unexpected(path.toStdString() + ": cannot encode the image as PNG");
    return writeWhole(path, QByteArrayView(bytes.data(), static_cast<qsizetype>(bytes.size())));
}

// What is not in the recording before the next line; nothing when nothing is missing.
QByteArray gapLine(const std::vector<long long> &missing, long long cameraSkipped)
{
    if (missing.empty() && cameraSkipped == 0)
        return {};
    QJsonObject line;
    if (!missing.empty()) {
        QJsonArray sequences;
        for (long long sequence : missing)
            sequences.append(sequence);
        line.insert("missing", sequences);
    }
    if (cameraSkipped != 0)
        line.insert("camera_skipped", cameraSkipped);
    return QJsonDocument(line).toJson(QJsonDocument::Compact) + '\n';
}

} // namespace

SessionRecorder::SessionRecorder()
    : SessionRecorder(Options{})
{
}

SessionRecorder::SessionRecorder(Options options)
    : m_nextOptions(std::move(options))
{
}

void SessionRecorder::setOptions(Options options)
{
    const std::lock_guard control(m_controlMutex);
    m_nextOptions = std::move(options);
}

SessionRecorder::~SessionRecorder()
{
    stop();
}

SessionRecorder::ImageWriter SessionRecorder::pngWriter()
{
    return writePng;
}

std::expected<void, std::string> SessionRecorder::start(const QString &folder, const std::string &sourceDescription,
                                                        const Settings &settings,
                                                        const std::optional<StereoCalibration> &calibration)
{
    stop();
    const std::lock_guard control(m_controlMutex);
    QDir dir(folder);
    if (!dir.mkpath(QStringLiteral("frames")))
        return std::unexpected(folder.toStdString() + ": cannot create the recording folder");
    if (dir.exists(QStringLiteral("frames.jsonl")))
        return std::unexpected(folder.toStdString() + ": already holds a recording; choose an empty folder");

    QJsonObject session{
        {"format", "stereoavoid-session"},
        {"version", 1},
        {"program", QStringLiteral("stereo-avoid %1").arg(QLatin1String(kVersion))},
        {"started", QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)},
        {"source", QString::fromStdString(sourceDescription)},
        {"settings", settingsToJson(settings)},
    };
    if (calibration) {
        if (auto written = writeCalibration(*calibration, dir.filePath(QStringLiteral("calibration.yaml")).toStdString());
            !written)
            return std::unexpected(written.error());
        session.insert("calibration", QStringLiteral("calibration.yaml"));
    }
    if (auto written = writeWhole(dir.filePath(QStringLiteral("session.json")), QJsonDocument(session).toJson()); !written)
        return written;

    m_options = m_nextOptions; // no thread of the last recording reads them any more
    if (!m_options.writeImage)
        m_options.writeImage = pngWriter();
    m_folder = folder;
    m_frames.setFileName(dir.filePath(QStringLiteral("frames.jsonl")));
    if (!m_frames.open(QIODevice::WriteOnly | QIODevice::Append))
        return std::unexpected(m_frames.fileName().toStdString() + ": cannot be opened: " + m_frames.errorString().toStdString());
    {
        const std::lock_guard lock(m_mutex);
        m_queue.clear();
        m_missing.clear();
        m_cameraSkipped = 0;
        m_recorded = 0;
        m_dropped = 0;
        m_accepting = true;
    }
    m_thread = std::thread([this] { writeLoop(); });
    return {};
}

bool SessionRecorder::record(const CapturedPair &pair, long long cameraSkipped)
{
    {
        const std::lock_guard lock(m_mutex);
        if (!m_accepting)
            return false;
        if (m_queue.size() >= std::max<std::size_t>(1, m_options.queueCapacity)) {
            // The newest is left out rather than an older one: what is queued stays in order
            // and the gap is one run of numbers.
            m_missing.push_back(pair.sequence);
            m_cameraSkipped += cameraSkipped;
            ++m_dropped;
            return false;
        }
        m_queue.push_back(Queued{pair, std::exchange(m_missing, {}), std::exchange(m_cameraSkipped, 0) + cameraSkipped});
    }
    m_queueChanged.notify_all();
    return true;
}

bool SessionRecorder::waitForRoom(std::chrono::milliseconds timeout)
{
    std::unique_lock lock(m_mutex);
    return m_queueChanged.wait_for(lock, timeout, [this] {
        return !m_accepting || m_queue.size() < std::max<std::size_t>(1, m_options.queueCapacity);
    });
}

long long SessionRecorder::stop()
{
    const std::lock_guard control(m_controlMutex);
    if (!m_thread.joinable())
        return 0;
    long long abandoned = 0;
    {
        std::unique_lock lock(m_mutex);
        m_accepting = false;
        m_queueChanged.notify_all();
        const bool drained = m_queue.empty()
            || (m_options.stopLimit.count() > 0
                && m_queueChanged.wait_for(lock, m_options.stopLimit, [this] { return m_queue.empty(); }));
        if (!drained) {
            // Listed as missing, in order, ahead of what was left out after the last one queued.
            std::vector<long long> missing;
            for (const Queued &item : m_queue) {
                missing.insert(missing.end(), item.missingBefore.begin(), item.missingBefore.end());
                missing.push_back(item.pair.sequence);
                m_cameraSkipped += item.cameraSkippedBefore;
            }
            missing.insert(missing.end(), m_missing.begin(), m_missing.end());
            m_missing = std::move(missing);
            abandoned = static_cast<long long>(m_queue.size());
            m_dropped += abandoned;
            m_queue.clear();
        }
    }
    m_queueChanged.notify_all();
    m_thread.join(); // bounded: at most the pair being written when the limit ran out
    return abandoned;
}

void SessionRecorder::setStopListener(StopListener listener)
{
    const std::lock_guard lock(m_mutex);
    m_listener = std::move(listener);
}

void SessionRecorder::writeLoop()
{
    for (;;) {
        Queued item;
        {
            std::unique_lock lock(m_mutex);
            m_queueChanged.wait(lock, [this] { return !m_queue.empty() || !m_accepting; });
            if (m_queue.empty())
                break; // stopped, and all that was queued is written or abandoned
            item = std::move(m_queue.front());
            m_queue.pop_front();
        }
        m_queueChanged.notify_all(); // room for the producer; stop() may be waiting for the last one
        if (auto written = writeFrame(item); !written) {
            failed(written.error());
            return;
        }
        ++m_recorded;
    }
    QByteArray gap;
    {
        const std::lock_guard lock(m_mutex);
        gap = gapLine(m_missing, m_cameraSkipped);
        m_missing.clear();
        m_cameraSkipped = 0;
    }
    if (!gap.isEmpty()) {
        if (auto written = appendLines(gap); !written) {
            failed(written.error());
            return;
        }
    }
    m_frames.close();
}

std::expected<void, std::string> SessionRecorder::writeFrame(const Queued &item)
{
    const CapturedPair &pair = item.pair;
    const ImageWriter &writeImage = m_options.writeImage;
    const QString stem = QStringLiteral("frames/%1").arg(pair.sequence, 6, 10, QLatin1Char('0'));
    const QDir dir(m_folder);
    const QString left = stem + QStringLiteral("_left.png");
    const QString right = stem + QStringLiteral("_right.png");
    if (auto written = writeImage(dir.filePath(left), pair.left); !written)
        return written;
    if (auto written = writeImage(dir.filePath(right), pair.right); !written)
        return written;
    const QJsonObject line{{"sequence", pair.sequence},
                           {"timestamp_us", static_cast<qint64>(pair.timestampUs)},
                           {"origin", QString::fromStdString(pair.origin)},
                           {"left", left},
                           {"right", right}};
    // The gap goes with the frame after it, in one write: both lines, or neither, on disk.
    return appendLines(gapLine(item.missingBefore, item.cameraSkippedBefore)
                       + QJsonDocument(line).toJson(QJsonDocument::Compact) + '\n');
}

std::expected<void, std::string> SessionRecorder::appendLines(const QByteArray &bytes)
{
    if (m_frames.write(bytes) != bytes.size() || !m_frames.flush())
        return std::unexpected(m_frames.fileName().toStdString() + ": cannot be written ("
                               + m_frames.errorString().toStdString() + "; is the disk full?)");
    return {};
}

void SessionRecorder::failed(const std::string &message)
{
    StopListener listener;
    {
        const std::lock_guard lock(m_mutex);
        m_accepting = false;
        m_dropped += static_cast<long long>(m_queue.size());
        m_queue.clear();
        m_missing.clear();
        listener = m_listener;
    }
    m_queueChanged.notify_all();
    m_frames.close();
    if (listener)
        listener("recording stopped: " + message);
}

} // namespace stereoavoid
