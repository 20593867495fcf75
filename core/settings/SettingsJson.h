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

// A profile's "camera" object: {"exposure": "auto", "gain": "250", "white-balance": "512,640"},
// only the features that are set, each as the command line's text (a number is also taken for
// exposure, gain and shutter). Empty settings give an empty object.
QJsonObject cameraSettingsToJson(const CameraSettings &camera);
// Features absent from the object keep the values of `base`. An unknown feature or a bad value
// is an error that names the field ("field 'camera.gain': 'x' is not a number; allowed: ..."),
// and nothing is applied.
std::expected<CameraSettings, std::string> cameraSettingsFromJson(const QJsonValue &json, const CameraSettings &base = {});

} // namespace stereoavoid
