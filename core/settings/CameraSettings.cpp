#include "core/settings/CameraSettings.h"

#include <array>
#include <charconv>
#include <cmath>

namespace stereoavoid {

namespace {

std::string_view trimmed(std::string_view text)
{
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
        text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
        text.remove_suffix(1);
    return text;
}

std::optional<double> number(std::string_view text)
{
    text = trimmed(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

std::string formatNumber(double value)
{
    std::array<char, 32> buffer{};
    const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return ec == std::errc() ? std::string(buffer.data(), end) : std::to_string(value);
}

} // namespace

std::string_view toString(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return "exposure";
    case CameraFeature::Gain: return "gain";
    case CameraFeature::Shutter: return "shutter";
    case CameraFeature::WhiteBalance: return "white-balance";
    }
    return "unknown";
}

std::optional<CameraFeature> cameraFeatureNamed(std::string_view name)
{
    for (const CameraFeature feature : kCameraFeatures) {
        if (toString(feature) == name)
            return feature;
    }
    return std::nullopt;
}

std::optional<CameraFeatureValue> &CameraSettings::operator[](CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return exposure;
    case CameraFeature::Gain: return gain;
    case CameraFeature::Shutter: return shutter;
    case CameraFeature::WhiteBalance: break;
    }
    return whiteBalance;
}

const std::optional<CameraFeatureValue> &CameraSettings::operator[](CameraFeature feature) const
{
    return const_cast<CameraSettings &>(*this)[feature];
}

std::string_view allowedCameraFeatureValues(CameraFeature feature)
{
    if (feature == CameraFeature::WhiteBalance)
        return "auto or U,V (two numbers, blue then red, in the camera's own units)";
    return "auto or a number in the camera's own units";
}

std::expected<CameraFeatureValue, std::string> parseCameraFeatureValue(CameraFeature feature, std::string_view text)
{
    const std::string_view t = trimmed(text);
    const auto refused = [&](std::string_view problem) {
        return std::unexpected("'" + std::string(text) + "' " + std::string(problem) + "; allowed: "
                               + std::string(allowedCameraFeatureValues(feature)));
    };
    if (t == "auto")
        return CameraFeatureValue{};
    CameraFeatureValue value;
    value.automatic = false;
    if (feature != CameraFeature::WhiteBalance) {
        const auto parsed = number(t);
        if (!parsed)
            return refused("is not a number");
        value.value = *parsed;
        return value;
    }
    const auto comma = t.find(',');
    if (comma == std::string_view::npos)
        return refused("is not two values");
    const auto u = number(t.substr(0, comma));
    const auto v = number(t.substr(comma + 1));
    if (!u || !v)
        return refused("is not two numbers");
    value.value = *u;
    value.value2 = *v;
    return value;
}

std::string formatCameraFeatureValue(CameraFeature feature, const CameraFeatureValue &value)
{
    if (value.automatic)
        return "auto";
    if (feature == CameraFeature::WhiteBalance)
        return formatNumber(value.value) + "," + formatNumber(value.value2);
    return formatNumber(value.value);
}

} // namespace stereoavoid
