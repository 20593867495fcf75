#include "core/capture/dc1394/Bumblebee2Features.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stereoavoid {

namespace {

Dc1394Feature toBusFeature(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return Dc1394Feature::Exposure;
    case CameraFeature::Gain: return Dc1394Feature::Gain;
    case CameraFeature::Shutter: return Dc1394Feature::Shutter;
    case CameraFeature::WhiteBalance: return Dc1394Feature::WhiteBalance;
    }
    return Dc1394Feature::Exposure;
}

// IIDC absolute units: exposure is an EV offset, gain in dB, shutter in seconds.
std::string_view absoluteUnit(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return "EV";
    case CameraFeature::Gain: return "dB";
    case CameraFeature::Shutter: return "s";
    case CameraFeature::WhiteBalance: break;
    }
    return {};
}

// White balance has two values and no single absolute one: register units, always.
bool usesAbsolute(CameraFeature feature, const Dc1394FeatureInfo &info)
{
    return feature != CameraFeature::WhiteBalance && info.absoluteCapable;
}

std::string number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value);
    return text;
}

std::string name(CameraFeature feature)
{
    return std::string(bumblebee2FeatureName(feature));
}

std::string rangeText(double minimum, double maximum, std::string_view unit)
{
    const std::string suffix = unit.empty() ? std::string(" (register units)") : " " + std::string(unit);
    return number(minimum) + " to " + number(maximum) + suffix;
}

std::string monoReason()
{
    return "white balance needs colour: this camera streams MONO16 (monochrome)";
}

std::unexpected<std::string> refused(CameraFeature feature, const std::string &why)
{
    return std::unexpected(name(feature) + ": " + why);
}

// Whole register units within [minimum, maximum], or why not.
std::optional<std::string> checkRegisterValue(double value, const Dc1394FeatureInfo &info)
{
    const std::string range = rangeText(info.minimum, info.maximum, {});
    if (!std::isfinite(value) || std::abs(value - std::round(value)) > 1e-9)
        return number(value) + " is not a whole register value; the camera's range is " + range;
    if (value < double(info.minimum) || value > double(info.maximum))
        return number(value) + " is outside the camera's range " + range;
    return std::nullopt;
}

} // namespace

std::string_view bumblebee2FeatureName(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return "exposure";
    case CameraFeature::Gain: return "gain";
    case CameraFeature::Shutter: return "shutter";
    case CameraFeature::WhiteBalance: return "white-balance";
    }
    return "feature";
}

std::optional<CameraFeatureValue> &bumblebee2Setting(CameraSettings &settings, CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return settings.exposure;
    case CameraFeature::Gain: return settings.gain;
    case CameraFeature::Shutter: return settings.shutter;
    case CameraFeature::WhiteBalance: return settings.whiteBalance;
    }
    return settings.exposure;
}

CameraFeatureState readBumblebee2Feature(Dc1394Bus &bus, CameraFeature feature, bool colourStream)
{
    CameraFeatureState state;
    state.feature = feature;
    if (feature == CameraFeature::WhiteBalance && !colourStream) {
        state.unavailableReason = monoReason();
        return state;
    }
    const auto info = bus.featureInfo(toBusFeature(feature));
    if (!info) {
        state.unavailableReason = info.error();
        return state;
    }
    if (!info->present) {
        state.unavailableReason = "this camera has no " + name(feature) + " control";
        return state;
    }
    if (!info->hasAuto && !info->hasManual) {
        state.unavailableReason = "this camera's " + name(feature) + " has neither an automatic nor a manual mode";
        return state;
    }
    state.available = true;
    state.hasAuto = info->hasAuto;
    state.hasManual = info->hasManual;
    state.current.automatic = info->automatic && info->on;
    if (usesAbsolute(feature, *info)) {
        state.unit = std::string(absoluteUnit(feature));
        state.minimum = info->absoluteMinimum;
        state.maximum = info->absoluteMaximum;
        state.current.value = info->absoluteValue;
    } else {
        state.minimum = info->minimum;
        state.maximum = info->maximum;
        state.current.value = info->value;
        if (feature == CameraFeature::WhiteBalance)
            state.current.value2 = info->value2;
    }
    return state;
}

Dc1394Result<> setBumblebee2Feature(Dc1394Bus &bus, CameraFeature feature, const CameraFeatureValue &value,
                                    bool colourStream)
{
    if (feature == CameraFeature::WhiteBalance && !colourStream)
        return refused(feature, monoReason());
    const Dc1394Feature busFeature = toBusFeature(feature);
    const auto info = bus.featureInfo(busFeature);
    if (!info)
        return refused(feature, info.error());
    if (!info->present)
        return refused(feature, "this camera has no " + name(feature) + " control");
    if (value.automatic && !info->hasAuto)
        return refused(feature, "this camera has no automatic " + name(feature));
    if (!value.automatic && !info->hasManual)
        return refused(feature, "this camera's " + name(feature) + " cannot be set by hand");

    // Everything is checked before the first write, so that a refusal changes nothing.
    const bool absolute = !value.automatic && usesAbsolute(feature, *info);
    if (!value.automatic) {
        if (absolute) {
            // The camera's float bounds, widened by a rounding step so that a bound typed back in passes.
            const double slack = 1e-6 * std::max(1.0, double(info->absoluteMaximum) - double(info->absoluteMinimum));
            if (!std::isfinite(value.value) || value.value < info->absoluteMinimum - slack
                || value.value > info->absoluteMaximum + slack) {
                return refused(feature, number(value.value) + " " + std::string(absoluteUnit(feature))
                                            + " is outside the camera's range "
                                            + rangeText(info->absoluteMinimum, info->absoluteMaximum, absoluteUnit(feature)));
            }
        } else {
            if (auto why = checkRegisterValue(value.value, *info))
                return refused(feature, *why);
            if (feature == CameraFeature::WhiteBalance) {
                if (auto why = checkRegisterValue(value.value2, *info))
                    return refused(feature, "V/R " + *why);
            }
        }
    }

    auto step = [&](Dc1394Result<> result) -> Dc1394Result<> {
        if (!result)
            return refused(feature, result.error());
        return {};
    };
    if (info->switchable && !info->on) {
        if (auto on = step(bus.setFeaturePower(busFeature, true)); !on)
            return on;
    }
    if (auto mode = step(bus.setFeatureAutomatic(busFeature, value.automatic)); !mode)
        return mode;
    if (value.automatic)
        return {};
    if (absolute) {
        if (!info->absoluteOn) {
            if (auto control = step(bus.setFeatureAbsoluteControl(busFeature, true)); !control)
                return control;
        }
        const float wanted = std::clamp(static_cast<float>(value.value), info->absoluteMinimum, info->absoluteMaximum);
        return step(bus.setFeatureAbsoluteValue(busFeature, wanted));
    }
    // A camera in absolute mode ignores the register value: switch it off first.
    if (info->absoluteCapable && info->absoluteOn) {
        if (auto control = step(bus.setFeatureAbsoluteControl(busFeature, false)); !control)
            return control;
    }
    const auto registerValue = static_cast<std::uint32_t>(std::llround(value.value));
    if (feature == CameraFeature::WhiteBalance)
        return step(bus.setWhiteBalance(registerValue, static_cast<std::uint32_t>(std::llround(value.value2))));
    return step(bus.setFeatureValue(busFeature, registerValue));
}

Dc1394Result<> applyBumblebee2Settings(Dc1394Bus &bus, const CameraSettings &settings, bool colourStream)
{
    CameraSettings copy = settings;
    for (CameraFeature feature : kCameraFeatures) {
        const std::optional<CameraFeatureValue> &wanted = bumblebee2Setting(copy, feature);
        if (!wanted)
            continue;
        if (auto set = setBumblebee2Feature(bus, feature, *wanted, colourStream); !set)
            return set;
    }
    return {};
}

} // namespace stereoavoid
