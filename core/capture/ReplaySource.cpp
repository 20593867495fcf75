#include "core/capture/ReplaySource.h"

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
    source->m_recordedPace = options.framesPerSecond < 0.0;
    if (session.contains("calibration"))
        source->m_calibrationFile = dir.filePath(session.value("calibration").toString()).toStdString();
    if (auto settings = settingsFromJson(session.value("settings").toObject()))
        source->m_settings = *settings;

    std::vector<Pair> frames;
    QFile framesFile(dir.filePath(QStringLiteral("frames.jsonl")));
    if (framesFile.open(QIODevice::ReadOnly)) {
        while (!framesFile.atEnd()) {
            const QByteArray line = framesFile.readLine();
            if (!line.endsWith('\n'))
                break; // the last line of a recording that was killed while writing it
            const QJsonObject o = QJsonDocument::fromJson(line).object();
            if (!o.contains("left") || !o.contains("right"))
                continue; // a gap line ({"missing":[...]}): what the recorder left out, no frame
            Pair frame{dir.filePath(o.value("left").toString()).toStdString(),
                       dir.filePath(o.value("right").toString()).toStdString(), o.value("origin").toString().toStdString(),
                       static_cast<std::int64_t>(o.value("timestamp_us").toInteger())};
            if (!QFile::exists(QString::fromStdString(frame.left)) || !QFile::exists(QString::fromStdString(frame.right)))
                continue;
            if (frame.origin.empty())
                frame.origin = frame.left;
            frames.push_back(std::move(frame));
        }
    }
    if (frames.empty())
        return std::unexpected(folder + ": the recording holds no complete frame");
    source->setPairs(std::move(frames), options.loop, options.framesPerSecond);
    return source;
}

std::chrono::microseconds ReplaySource::gapBefore(std::size_t index) const
{
    if (!m_recordedPace)
        return PairListSource::gapBefore(index);
    // The recorded pace: wait as long as the camera did between these two frames.
    if (index == 0)
        return std::chrono::microseconds(0);
    return std::chrono::microseconds(
        std::clamp<std::int64_t>(pairs()[index].timestampUs - pairs()[index - 1].timestampUs, 0, 5'000'000));
}

} // namespace stereoavoid
