#pragma once

#include "core/settings/Settings.h"

#include <QString>
#include <QStringList>

#include <expected>
#include <string>

namespace stereoavoid {

// A named profile: settingsToJson(settings) plus {"name": NAME} and, when any is set, the camera
// settings as {"camera": {"exposure": "auto", "gain": "250", ...}} (cameraSettingsToJson), written as a whole file so that
// a crash never leaves half a profile behind. Refuses settings that would not load back.
std::expected<void, std::string> saveProfile(const QString &path, const Settings &settings, const QString &name);

// Reads a profile; parameters it does not mention keep the values of `current`. Every error
// names the file (and the field, when one is at fault), and nothing is applied.
std::expected<Settings, std::string> loadProfile(const QString &path, const Settings &current);

// The profiles in one folder, one NAME.json file each, with names made safe as file names.
class ProfileLibrary
{
public:
    // The user's profiles: QStandardPaths::AppConfigLocation + "/profiles".
    static QString defaultFolder();

    explicit ProfileLibrary(QString folder = defaultFolder());

    const QString &folder() const { return m_folder; }

    // Sorted; the name stored in each file when it matches the file's name, else the file's
    // base name, so that pathOf(name) is always that file.
    QStringList names() const;
    std::expected<void, std::string> save(const QString &name, const Settings &settings) const;
    std::expected<Settings, std::string> load(const QString &name, const Settings &current) const;
    std::expected<void, std::string> remove(const QString &name) const;
    // Empty when the name has nothing usable in a file name.
    QString pathOf(const QString &name) const;

    // Letters, digits, space, '-', '_' and '.' are kept, anything else becomes '_'; no leading
    // dot (no hidden files, no "..").
    static QString fileNameOf(const QString &name);

private:
    QString m_folder;
};

} // namespace stereoavoid
