#pragma once

#include "core/settings/Settings.h"

#include <expected>
#include <functional>
#include <string>
#include <string_view>

namespace stereoavoid {

// How a message names a setting: "--threshold" on the command line, or a profile and its key.
using SettingName = std::function<std::string(std::string_view key)>;
std::string optionName(std::string_view key);

// Settings that cannot work (SPEC 4a), refused rather than run: T must be below the largest
// disparity searched (else no pixel is ever above T and every window reads as free), and the row
// band must hold at least one row at the processed height (0: the height is not known yet, so
// only T is checked). The message names the setting, the search range and the largest T allowed.
std::expected<void, std::string> checkReachable(const Settings &settings, int processedHeight,
                                                const SettingName &name = optionName);

} // namespace stereoavoid
