#pragma once

#include <QString>

namespace stereoavoid::UiSettings {

// QSettings keys, in one place.
inline const QString kGeometry = QStringLiteral("window/geometry");
inline const QString kState = QStringLiteral("window/state");
inline const QString kStacked = QStringLiteral("view/stacked");
inline const QString kTintAbove = QStringLiteral("view/tintAboveThreshold");
inline const QString kUdpTarget = QStringLiteral("teleop/udpTarget"); // the stream itself starts off
inline const QString kHoldFrames = QStringLiteral("teleop/holdFrames");
inline const QString kHoldMs = QStringLiteral("teleop/holdMs");
inline const QString kStaleMs = QStringLiteral("teleop/staleMs");
inline const QString kLastSettings = QStringLiteral("session/settings"); // settingsToJson, as text

} // namespace stereoavoid::UiSettings
