#pragma once

#include <QString>

namespace stereoavoid::UiSettings {

// QSettings keys, in one place.
inline const QString kGeometry = QStringLiteral("window/geometry");
inline const QString kState = QStringLiteral("window/state");
inline const QString kStacked = QStringLiteral("view/stacked");
inline const QString kTintAbove = QStringLiteral("view/tintAboveThreshold");
inline const QString kLastSettings = QStringLiteral("session/settings"); // settingsToJson, as text

} // namespace stereoavoid::UiSettings
