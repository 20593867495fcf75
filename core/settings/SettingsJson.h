#pragma once

#include "core/settings/Settings.h"

#include <QJsonObject>

#include <expected>
#include <string>

namespace stereoavoid {

// Settings as versioned JSON, through the parameter table: {"format": "stereoavoid-settings",
// "version": 1, "parameters": {"threshold": 120, "method": "multi", ...}}. Profiles and
// recordings use it.
QJsonObject settingsToJson(const Settings &settings);

// Reads what settingsToJson wrote. Parameters that are absent keep the values of `base`; a
// wrong version, an unknown parameter or a bad value is an error that names the field, and
// nothing is applied.
std::expected<Settings, std::string> settingsFromJson(const QJsonObject &json, const Settings &base = {});

} // namespace stereoavoid
