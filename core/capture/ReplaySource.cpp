#include "core/capture/ReplaySource.h"

#include "core/io/ImagePairReader.h"
#include "core/settings/SettingsJson.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

namespace stereoavoid {

std::expected<std::unique_ptr<ReplaySource>, std::string> ReplaySource::fromFolder(const std::string &folder,
                                                                                   Options options)
{
    const QDir dir(QString::fromStdString(folder));
    QFile sessionFile(dir.filePath(QStringLiteral("session.json")));
    if (!sessionFile.open(QIODevice::ReadOnly))
        return std::unexpected(sessionFile.fileName().toStdString() + ": no recording here (session.json cannot be read)");
    QJsonParseError error;
    const QJsonObject session = QJsonDocument::fromJson(sessionFile.readAll(), &error).object();
    if (error.error != QJsonParseError::NoError || session.value("format").toString() != QLatin1String("stereoavoid-session"))
        return std::unexpected(sessionFile.fileName().toStdString() + ": not a StereoAvoid session file");

    std::unique_ptr<ReplaySource> source(new ReplaySource);
    source->m_folder = folder;
    source->m_options = options;
    if (session.contains("calibration"))
        source->m_calibrationFile = dir.filePath(session.value("calibration").toString()).toStdString();
    if (auto settings = settingsFromJson(session.value("settings").toObject()))
        source->m_settings = *settings;

    QFile framesFile(dir.filePath(QStringLiteral("frames.jsonl")));
    if (framesFile.open(QIODevice::ReadOnly)) {
        while (!framesFile.atEnd()) {
            const QByteArray line = framesFile.readLine();
            if (!line.endsWith('\n'))
                break; // the last line of a recording that was killed while writing it
            const QJsonObject o = QJsonDocument::fromJson(line).object();
            Frame frame{dir.filePath(o.value("left").toString()).toStdString(),
                        dir.filePath(o.value("right").toString()).toStdString(), o.value("origin").toString().toStdString(),
                        static_cast<std::int64_t>(o.value("timestamp_us").toInteger())};
            if (o.isEmpty() || !QFile::exists(QString::fromStdString(frame.left)) || !QFile::exists(QString::fromStdString(frame.right)))
                continue;
            source->m_frames.push_back(std::move(frame));
        }
    }
    if (source->m_frames.empty())
        return std::unexpected(folder + ": the recording holds no complete frame");
    if (options.framesPerSecond > 0.0)
        source->m_clock.setPeriod(std::chrono::microseconds(static_cast<long long>(1e6 / options.framesPerSecond)));
    return source;
}

std::expected<void, std::string> ReplaySource::openDevice()
{
    m_next = 0;
    m_clock.restart();
    reportStatus(SourceState::Streaming);
    return {};
}

std::expected<CapturedPair, GrabError> ReplaySource::grabFrame(std::chrono::milliseconds)
{
    if (m_next >= m_frames.size()) {
        if (!m_options.loop)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": end of the recording"});
        m_next = 0;
    }
    std::chrono::microseconds gap = m_clock.period();
    if (m_options.framesPerSecond < 0.0) {
        // The recorded pace: wait as long as the camera did between these two frames.
        gap = std::chrono::microseconds(
            m_next == 0 ? 0
                        : std::clamp<std::int64_t>(m_frames[m_next].timestampUs - m_frames[m_next - 1].timestampUs, 0,
                                                   5'000'000));
    }
    if (!m_clock.waitAfter(gap))
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": closed"});

    const Frame &frame = m_frames[m_next++];
    auto pair = readImagePair(frame.left, frame.right);
    if (!pair)
        return std::unexpected(GrabError{GrabError::Kind::Failed, pair.error()});
    CapturedPair captured;
    captured.left = std::move(pair->left);
    captured.right = std::move(pair->right);
    captured.origin = frame.origin.empty() ? frame.left : frame.origin;
    return captured;
}

void ReplaySource::closeDevice() { m_clock.cancel(); }

} // namespace stereoavoid
