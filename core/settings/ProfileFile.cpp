#include "core/settings/ProfileFile.h"

#include "core/base/FileWrite.h"
#include "core/settings/SettingsJson.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QStandardPaths>

#include <utility>

namespace stereoavoid {

namespace {

// A profile is a few kilobytes; anything far larger is not one, and is not read into memory.
constexpr qint64 kMaxProfileBytes = 1 << 20;
constexpr qsizetype kMaxFileNameLength = 120;
const QLatin1String kSuffix(".json");

std::string prefixed(const QString &path, const std::string &message)
{
    return path.toStdString() + ": " + message;
}

// The profile's JSON object, or an error naming the file.
std::expected<QJsonObject, std::string> readObject(const QString &path)
{
    const QFileInfo info(path);
    if (!info.exists())
        return std::unexpected(prefixed(path, "no such file"));
    if (info.isDir())
        return std::unexpected(prefixed(path, "is a folder, not a profile file"));
    if (info.size() > kMaxProfileBytes)
        return std::unexpected(prefixed(path, "too large to be a profile (" + std::to_string(info.size())
                                                  + " bytes)"));
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return std::unexpected(prefixed(path, "cannot be read: " + file.errorString().toStdString()));
    const QByteArray bytes = file.readAll();
    if (bytes.trimmed().isEmpty())
        return std::unexpected(prefixed(path, "the file is empty"));
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
    if (error.error != QJsonParseError::NoError)
        return std::unexpected(prefixed(path, "not JSON: " + error.errorString().toStdString() + " at offset "
                                                  + std::to_string(error.offset)));
    if (!document.isObject())
        return std::unexpected(prefixed(path, "not a StereoAvoid profile: expected a JSON object"));
    return document.object();
}

} // namespace

std::expected<void, std::string> saveProfile(const QString &path, const Settings &settings, const QString &name)
{
    QJsonObject json = settingsToJson(settings);
    // What cannot be loaded back must not be written: the operator would only find out later.
    if (auto check = settingsFromJson(json); !check)
        return std::unexpected(prefixed(path, "not saved: " + check.error()));
    json.insert(QStringLiteral("name"), name);
    if (!settings.camera.empty())
        json.insert(QStringLiteral("camera"), cameraSettingsToJson(settings.camera));

    if (auto written = writeWholeFile(path, QJsonDocument(json).toJson(QJsonDocument::Indented)); !written)
        return std::unexpected(prefixed(path, "cannot be written: " + written.error().reason));
    return {};
}

std::expected<Settings, std::string> loadProfile(const QString &path, const Settings &current)
{
    const auto json = readObject(path);
    if (!json)
        return std::unexpected(json.error());
    if (json->contains(QStringLiteral("name")) && !json->value(QStringLiteral("name")).isString())
        return std::unexpected(prefixed(path, "field 'name': is not a string"));
    auto settings = settingsFromJson(*json, current);
    if (!settings)
        return std::unexpected(prefixed(path, settings.error()));
    if (json->contains(QStringLiteral("camera"))) {
        auto camera = cameraSettingsFromJson(json->value(QStringLiteral("camera")), current.camera);
        if (!camera)
            return std::unexpected(prefixed(path, camera.error()));
        settings->camera = *camera;
    }
    return settings;
}

QString ProfileLibrary::defaultFolder()
{
    return QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation) + QStringLiteral("/profiles");
}

ProfileLibrary::ProfileLibrary(QString folder)
    : m_folder(std::move(folder))
{
}

QString ProfileLibrary::fileNameOf(const QString &name)
{
    QString safe;
    safe.reserve(name.size());
    for (const QChar c : name.trimmed()) {
        const bool kept = c.isLetterOrNumber() || c == QLatin1Char(' ') || c == QLatin1Char('-')
            || c == QLatin1Char('_') || c == QLatin1Char('.');
        safe.append(kept ? c : QLatin1Char('_'));
    }
    while (safe.startsWith(QLatin1Char('.')))
        safe.remove(0, 1);
    return safe.left(kMaxFileNameLength).trimmed();
}

QString ProfileLibrary::pathOf(const QString &name) const
{
    const QString file = fileNameOf(name);
    if (file.isEmpty())
        return {};
    return QDir(m_folder).filePath(file + kSuffix);
}

QStringList ProfileLibrary::names() const
{
    QStringList result;
    const QFileInfoList files =
        QDir(m_folder).entryInfoList({QStringLiteral("*") + kSuffix}, QDir::Files | QDir::Readable, QDir::Name);
    for (const QFileInfo &file : files) {
        const QString base = file.completeBaseName();
        QString name = base;
        if (const auto json = readObject(file.filePath())) {
            const QString stored = json->value(QStringLiteral("name")).toString();
            if (!stored.isEmpty() && fileNameOf(stored) == base)
                name = stored;
        }
        result.append(name);
    }
    result.sort(Qt::CaseInsensitive);
    return result;
}

std::expected<void, std::string> ProfileLibrary::save(const QString &name, const Settings &settings) const
{
    const QString path = pathOf(name);
    if (path.isEmpty())
        return std::unexpected("profile name '" + name.toStdString() + "' has nothing usable as a file name");
    if (!QDir().mkpath(m_folder))
        return std::unexpected(prefixed(m_folder, "cannot create the profile folder"));
    return saveProfile(path, settings, name.trimmed());
}

std::expected<Settings, std::string> ProfileLibrary::load(const QString &name, const Settings &current) const
{
    const QString path = pathOf(name);
    if (path.isEmpty())
        return std::unexpected("no profile named '" + name.toStdString() + "'");
    return loadProfile(path, current);
}

std::expected<void, std::string> ProfileLibrary::remove(const QString &name) const
{
    const QString path = pathOf(name);
    if (path.isEmpty() || !QFileInfo::exists(path))
        return std::unexpected("no profile named '" + name.toStdString() + "' in " + m_folder.toStdString());
    QFile file(path);
    if (!file.remove())
        return std::unexpected(prefixed(path, "cannot be removed: " + file.errorString().toStdString()));
    return {};
}

} // namespace stereoavoid
