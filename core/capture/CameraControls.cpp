#include "core/capture/CameraControls.h"

#include <array>
#include <charconv>

namespace stereoavoid {

namespace {

std::string formatNumber(double value)
{
    std::array<char, 32> buffer{};
    const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return ec == std::errc() ? std::string(buffer.data(), end) : std::to_string(value);
}

std::string range(const CameraFeatureState &state)
{
    std::string text = formatNumber(state.minimum) + " to " + formatNumber(state.maximum);
    if (!state.unit.empty())
        text += " " + state.unit;
    return text;
}

} // namespace

std::expected<void, std::string> checkCameraFeatureValue(const CameraFeatureState &state, const CameraFeatureValue &value)
{
    const std::string name(toString(state.feature));
    if (!state.available)
        return std::unexpected(name + ": " + (state.unavailableReason.empty() ? "this camera has no " + name + " control"
                                                                              : state.unavailableReason));
    if (value.automatic) {
        if (!state.hasAuto)
            return std::unexpected(name + ": this camera has no automatic " + name + "; allowed: " + range(state));
        return {};
    }
    if (!state.hasManual)
        return std::unexpected(name + ": this camera sets its " + name + " only automatically; allowed: auto");
    const auto outside = [&](double v) { return !(v >= state.minimum && v <= state.maximum); };
    if (outside(value.value) || (state.feature == CameraFeature::WhiteBalance && outside(value.value2)))
        return std::unexpected(name + " " + formatCameraFeatureValue(state.feature, value)
                               + " is outside the camera's range " + range(state));
    return {};
}

std::expected<void, std::string> applyCameraSettings(CameraControls &controls, const CameraSettings &settings)
{
    for (const CameraFeature feature : kCameraFeatures) {
        const auto &value = settings[feature];
        if (!value)
            continue;
        if (auto set = controls.setCameraFeature(feature, *value); !set)
            return std::unexpected("--" + std::string(toString(feature)) + ": " + set.error());
    }
    return {};
}

} // namespace stereoavoid
