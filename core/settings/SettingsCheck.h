#pragma once

#include "core/settings/Settings.h"

#include <expected>
#include <functional>
#include <optional>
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

// Ground handling that cannot work (SPEC 4b): model and fit need a calibration (f, B, cy) and the
// camera's mount, each part given or known to the source (a simulated camera). The message names
// the missing option.
std::expected<void, std::string> checkGround(const GroundParameters &ground, bool calibrated,
                                             const std::optional<CameraMount> &sourceMount,
                                             const SettingName &name = optionName);
std::expected<void, std::string> checkGround(const Settings &settings, bool calibrated,
                                             const std::optional<CameraMount> &sourceMount,
                                             const SettingName &name = optionName);

} // namespace stereoavoid
