#pragma once

#include "core/teleop/SuggestionLink.h"

#include <QByteArray>
#include <QString>
#include <QVariant>

#include <optional>

namespace stereoavoid {

// What the operator window keeps between sessions (QSettings, keys in UiSettings.h): its
// geometry and docks, the views' arrangement when the operator chose one, the tint, the
// teleoperation hold and watchdog and the stream's target (the stream itself starts off), and the
// settings in force. Reading never fails: a missing or unusable value takes its default.
struct SavedWindowState {
    QByteArray geometry;
    QByteArray dockState;
    std::optional<bool> stacked; // none: the operator never chose
    bool tintAbove = true;
    TeleopOptions teleop;
    std::optional<QString> udpTarget;
    QString lastSettingsJson; // written only: main() reads it before there is a window

    static SavedWindowState read();
    void write() const;

    // A saved watchdog as the link takes it: 0 (the old "off") and anything unreadable become the
    // default 500 ms, the rest is clamped into 50..10000 ms.
    static std::int64_t usableStaleMs(const QVariant &saved);
};

} // namespace stereoavoid
