#include "core/capture/SessionRecorder.h"

#include "core/calibration/CalibrationWriter.h"
#include "core/settings/SettingsJson.h"
#include "core/base/FileWrite.h"
#include "core/base/Version.h"

#include <QDateTime>
#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/imgcodecs.hpp>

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

} // namespace

std::expected<void, std::string> SessionRecorder::start(const QString &folder, const std::string &sourceDescription,
                                                        const Settings &settings,
                                                        const std::optional<StereoCalibration> &calibration)
{
    stop();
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

    m_folder = folder;
    m_count = 0;
    m_frames.setFileName(dir.filePath(QStringLiteral("frames.jsonl")));
    if (!m_frames.open(QIODevice::WriteOnly | QIODevice::Append))
        return std::unexpected(m_frames.fileName().toStdString() + ": cannot be opened: " + m_frames.errorString().toStdString());
    return {};
}

std::expected<void, std::string> SessionRecorder::record(const CapturedPair &pair)
{
    if (!isRecording())
        return std::unexpected(std::string("not recording"));
    const QString stem = QStringLiteral("frames/%1").arg(pair.sequence, 6, 10, QLatin1Char('0'));
    const QDir dir(m_folder);
    const QString left = stem + QStringLiteral("_left.png");
    const QString right = stem + QStringLiteral("_right.png");
    auto written = writePng(dir.filePath(left), pair.left);
    if (written)
        written = writePng(dir.filePath(right), pair.right);
    if (written) {
        const QJsonObject line{{"sequence", pair.sequence},
                               {"timestamp_us", static_cast<qint64>(pair.timestampUs)},
                               {"origin", QString::fromStdString(pair.origin)},
                               {"left", left},
                               {"right", right}};
        const QByteArray bytes = QJsonDocument(line).toJson(QJsonDocument::Compact) + '\n';
        if (m_frames.write(bytes) != bytes.size() || !m_frames.flush())
            written = std::unexpected(m_frames.fileName().toStdString() + ": cannot be written ("
                                      + m_frames.errorString().toStdString() + "; is the disk full?)");
    }
    if (!written) {
        stop();
        return std::unexpected("recording stopped: " + written.error());
    }
    ++m_count;
    return {};
}

void SessionRecorder::stop()
{
    if (m_frames.isOpen())
        m_frames.close();
}

} // namespace stereoavoid
