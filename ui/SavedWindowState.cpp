#include "ui/SavedWindowState.h"

#include "ui/UiSettings.h"

#include <QSettings>

#include <algorithm>

namespace stereoavoid {

std::int64_t SavedWindowState::usableStaleMs(const QVariant &saved)
{
    bool ok = false;
    const qlonglong ms = saved.toLongLong(&ok);
    if (!ok || ms <= 0)
        return kDefaultStaleMs; // older versions saved 0 for a watchdog that was off
    return std::clamp<std::int64_t>(ms, kMinStaleMs, kMaxStaleMs);
}

SavedWindowState SavedWindowState::read()
{
    const QSettings settings;
    SavedWindowState s;
    s.geometry = settings.value(UiSettings::kGeometry).toByteArray();
    s.dockState = settings.value(UiSettings::kState).toByteArray();
    if (settings.contains(UiSettings::kStacked))
        s.stacked = settings.value(UiSettings::kStacked).toBool();
    s.tintAbove = settings.value(UiSettings::kTintAbove, true).toBool();
    s.teleop.hold.holdFrames = std::max(0, settings.value(UiSettings::kHoldFrames, 0).toInt());
    s.teleop.hold.holdMs = std::max<qlonglong>(0, settings.value(UiSettings::kHoldMs, 0).toLongLong());
    s.teleop.staleMs = usableStaleMs(settings.value(UiSettings::kStaleMs, qlonglong(kDefaultStaleMs)));
    if (settings.contains(UiSettings::kUdpTarget))
        s.udpTarget = settings.value(UiSettings::kUdpTarget).toString();
    s.lastSettingsJson = settings.value(UiSettings::kLastSettings).toString();
    return s;
}

void SavedWindowState::write() const
{
    QSettings settings;
    settings.setValue(UiSettings::kGeometry, geometry);
    settings.setValue(UiSettings::kState, dockState);
    if (stacked)
        settings.setValue(UiSettings::kStacked, *stacked);
    settings.setValue(UiSettings::kTintAbove, tintAbove);
    if (udpTarget)
        settings.setValue(UiSettings::kUdpTarget, *udpTarget);
    settings.setValue(UiSettings::kHoldFrames, teleop.hold.holdFrames);
    settings.setValue(UiSettings::kHoldMs, qlonglong(teleop.hold.holdMs));
    settings.setValue(UiSettings::kStaleMs, qlonglong(teleop.staleMs));
    settings.setValue(UiSettings::kLastSettings, lastSettingsJson);
}

} // namespace stereoavoid
