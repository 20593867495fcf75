// A profile file (--profile FILE, the tuning panel's Profiles) as it is loaded onto the current
// settings and checked; a profile that loads is saved again and must load back the same.

#include "core/settings/ProfileFile.h"
#include "core/settings/SettingsCheck.h"
#include "core/settings/SettingsJson.h"
#include "tests/fuzz/ScratchFolder.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const fuzz::ScratchFolder folder;
    if (!folder.isValid())
        return 0;
    const QString file = folder.write(QStringLiteral("profile.json"), fuzz::bytesOf(data, size));
    const auto loaded = loadProfile(file, Settings{});
    if (!loaded)
        return 0;
    if (loaded->matcher.validate())
        (void)checkReachable(*loaded, 0);
    (void)checkGround(*loaded, true, std::nullopt);
    (void)loaded->decisionParameters();

    // saveProfile refuses what would not load back; what it writes must load as it was.
    const QString again = folder.path(QStringLiteral("again.json"));
    if (!saveProfile(again, *loaded, QStringLiteral("again")))
        return 0;
    const auto reloaded = loadProfile(again, Settings{});
    if (!reloaded || settingsToJson(*reloaded) != settingsToJson(*loaded)
        || cameraSettingsToJson(reloaded->camera) != cameraSettingsToJson(loaded->camera)) {
        std::fprintf(stderr, "a saved profile does not load back as it was: %s\n",
                     reloaded ? "other values" : reloaded.error().c_str());
        std::abort();
    }
    return 0;
}
