#include "core/capture/ReplaySource.h"

#include "core/settings/SettingsJson.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

namespace stereoavoid {

namespace {

// The recording's folder, as a path and as the canonical one that every file it names must lie in.
struct RecordingFolder {
    QDir dir;
    QString canonical;

    bool holds(const QString &path) const { return path.startsWith(canonical + QLatin1Char('/')); }
};

// Where a file that the recording names (`key` of a line or of session.json) lies: inside the
// folder, or an error that says why not. A file that is not there is not an error (an empty
// path): a frame whose images did not make it to disk is left out.
std::expected<QString, std::string> fileOfRecording(const RecordingFolder &folder, const QJsonObject &o, const char *key)
{
    const QJsonValue value = o.value(QLatin1String(key));
    if (!value.isString() || value.toString().isEmpty())
        return std::unexpected(std::string("\"") + key + "\" is not a file name");
    const QString name = value.toString();
    const std::string named = std::string("\"") + key + "\" names " + name.toStdString();
    // Checked as written first: a file outside that is not there cannot be resolved.
    const QString path = folder.dir.filePath(name);
    if (QDir::isAbsolutePath(name) || !folder.holds(QDir::cleanPath(QDir(folder.canonical).absoluteFilePath(name))))
        return std::unexpected(named + ", outside the recording");
    const QFileInfo info(path);
    if (!info.exists())
        return QString();
    if (const QString canonical = info.canonicalFilePath(); !folder.holds(canonical))
        return std::unexpected(named + ", which leads outside the recording (to " + canonical.toStdString() + ")");
    if (!info.isFile())
        return std::unexpected(named + ", which is not a file");
    return path;
}

} // namespace

std::expected<std::unique_ptr<ReplaySource>, std::string> ReplaySource::fromFolder(const std::string &folder,
                                                                                   Options options)
{
    const RecordingFolder recording{QDir(QString::fromStdString(folder)),
                                    QFileInfo(QString::fromStdString(folder)).canonicalFilePath()};
    const QDir &dir = recording.dir;
    QFile sessionFile(dir.filePath(QStringLiteral("session.json")));
    if (recording.canonical.isEmpty() || !sessionFile.open(QIODevice::ReadOnly))
        return std::unexpected(sessionFile.fileName().toStdString() + ": no recording here (session.json cannot be read)");
    QJsonParseError error;
    const QJsonObject session = QJsonDocument::fromJson(sessionFile.readAll(), &error).object();
    if (error.error != QJsonParseError::NoError || session.value("format").toString() != QLatin1String("stereoavoid-session"))
        return std::unexpected(sessionFile.fileName().toStdString() + ": not a StereoAvoid session file");

    std::unique_ptr<ReplaySource> source(new ReplaySource);
    source->m_folder = folder;
    source->m_recordedPace = options.framesPerSecond < 0.0;
    if (session.contains("calibration")) {
        auto calibration = fileOfRecording(recording, session, "calibration");
        if (!calibration)
            return std::unexpected(sessionFile.fileName().toStdString() + ": " + calibration.error());
        // One that is not there is said by the calibration reader, as for any calibration file.
        source->m_calibrationFile = dir.filePath(session.value("calibration").toString()).toStdString();
    }
    if (auto settings = settingsFromJson(session.value("settings").toObject()))
        source->m_settings = *settings;

    std::vector<Pair> frames;
    QFile framesFile(dir.filePath(QStringLiteral("frames.jsonl")));
    const std::string framesName = framesFile.fileName().toStdString();
    if (framesFile.open(QIODevice::ReadOnly)) {
        for (int number = 1; !framesFile.atEnd(); ++number) {
            const QByteArray line = framesFile.readLine();
            if (!line.endsWith('\n'))
                break; // the last line of a recording that was killed while writing it
            if (line.trimmed().isEmpty())
                continue;
            const auto bad = [&](const std::string &why) { return framesName + ":" + std::to_string(number) + ": " + why; };
            QJsonParseError lineError;
            const QJsonDocument document = QJsonDocument::fromJson(line, &lineError);
            if (lineError.error != QJsonParseError::NoError || !document.isObject()) {
                source->m_badLine = bad(lineError.error != QJsonParseError::NoError
                                            ? "not JSON (" + lineError.errorString().toStdString() + ")"
                                            : std::string("not a JSON object"));
                break;
            }
            const QJsonObject o = document.object();
            if (!o.contains("left") && !o.contains("right")) {
                if (o.contains("missing") || o.contains("camera_skipped"))
                    continue; // a gap line: what the recorder left out, no frame
                source->m_badLine = bad("neither a frame (\"left\", \"right\") nor a gap (\"missing\")");
                break;
            }
            auto left = fileOfRecording(recording, o, "left");
            auto right = left ? fileOfRecording(recording, o, "right") : left;
            if (!left || !right) {
                source->m_badLine = bad(!left ? left.error() : right.error());
                break;
            }
            if (left->isEmpty() || right->isEmpty())
                continue;
            Pair frame{left->toStdString(), right->toStdString(), o.value("origin").toString().toStdString(),
                       static_cast<std::int64_t>(o.value("timestamp_us").toInteger())};
            if (frame.origin.empty())
                frame.origin = frame.left;
            frames.push_back(std::move(frame));
        }
    }
    if (frames.empty())
        return std::unexpected(!source->m_badLine.empty() ? source->m_badLine
                                                          : folder + ": the recording holds no complete frame");
    source->setPairs(std::move(frames), options.loop && source->m_badLine.empty(), options.framesPerSecond);
    return source;
}

std::expected<void, std::string> ReplaySource::openDevice()
{
    m_taken = 0;
    m_badLineSaid = false;
    return PairListSource::openDevice();
}

std::expected<CapturedPair, GrabError> ReplaySource::grabFrame(std::chrono::milliseconds timeout)
{
    // The frames before a bad line, then the bad line, then the end.
    if (!m_badLine.empty() && m_taken >= size()) {
        if (std::exchange(m_badLineSaid, true))
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": end of the recording"});
        return std::unexpected(GrabError{GrabError::Kind::Failed, m_badLine});
    }
    auto frame = PairListSource::grabFrame(timeout);
    if (frame || frame.error().kind == GrabError::Kind::Failed)
        ++m_taken; // a pair was used up, read or not
    return frame;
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
