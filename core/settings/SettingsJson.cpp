#include "core/settings/SettingsJson.h"

#include "core/base/QtText.h"
#include "core/settings/ParameterTable.h"

#include <QJsonArray>

#include <cmath>

namespace stereoavoid {

namespace {

constexpr int kVersion = 1;
const char *const kFormat = "stereoavoid-settings";

QJsonValue toJsonValue(const ParameterValue &value)
{
    if (const auto *real = std::get_if<double>(&value))
        return *real;
    if (const auto *band = std::get_if<Band>(&value))
        return QJsonArray{band->top, band->bottom};
    return QString::fromStdString(std::get<std::string>(value));
}

// JSON values become the text the table parses, so profiles and the command line share checks.
std::expected<std::string, std::string> toText(const ParameterSpec &spec, const QJsonValue &value)
{
    switch (spec.kind) {
    case ParameterKind::Integer:
    case ParameterKind::Real:
        if (!value.isDouble())
            return std::unexpected(std::string("is not a number"));
        return spec.format(ParameterValue(value.toDouble()));
    case ParameterKind::Choice:
        // A number among the choices ("downscale": 2) reads as its text; one too large for a
        // whole number is no choice (and must not reach the cast).
        if (value.isDouble()) {
            const double number = value.toDouble();
            if (number != std::floor(number) || std::abs(number) > 1e15)
                return std::unexpected(spec.format(ParameterValue(number)) + " is not one of " + spec.allowed());
            return std::to_string(static_cast<long long>(number));
        }
        if (!value.isString())
            return std::unexpected(std::string("is not a string"));
        return value.toString().toStdString();
    case ParameterKind::Fractions: {
        const QJsonArray pair = value.toArray();
        if (!value.isArray() || pair.size() != 2 || !pair[0].isDouble() || !pair[1].isDouble())
            return std::unexpected(std::string("is not a [TOP, BOTTOM] pair of numbers"));
        return spec.format(ParameterValue(Band{pair[0].toDouble(), pair[1].toDouble()}));
    }
    }
    return std::unexpected(std::string("has an unknown kind"));
}

} // namespace

QJsonObject settingsToJson(const Settings &settings)
{
    QJsonObject parameters;
    for (const ParameterSpec &spec : parameterTable()) {
        const ParameterValue value = spec.read(settings);
        if (spec.optional && std::isnan(std::get<double>(value)))
            continue; // unset: a profile that leaves it out leaves it unset
        parameters.insert(qs(spec.key), toJsonValue(value));
    }
    return QJsonObject{{"format", QLatin1String(kFormat)}, {"version", kVersion}, {"parameters", parameters}};
}

std::expected<Settings, std::string> settingsFromJson(const QJsonObject &json, const Settings &base)
{
    if (json.value("format").toString() != QLatin1String(kFormat))
        return std::unexpected(std::string("field 'format': expected \"") + kFormat + "\"");
    if (!json.value("version").isDouble() || json.value("version").toInt() != kVersion)
        return std::unexpected("field 'version': expected " + std::to_string(kVersion) + ", found "
                               + QJsonValue(json.value("version")).toVariant().toString().toStdString());
    if (!json.value("parameters").isObject())
        return std::unexpected(std::string("field 'parameters': expected an object"));

    Settings settings = base;
    const QJsonObject parameters = json.value("parameters").toObject();
    // In table order, so that "matcher" loads its defaults before the matcher's own parameters.
    for (const ParameterSpec &spec : parameterTable()) {
        const QString key = qs(spec.key);
        if (!parameters.contains(key))
            continue;
        auto text = toText(spec, parameters.value(key));
        if (!text)
            return std::unexpected("field '" + std::string(spec.key) + "': " + text.error());
        if (auto applied = applyParameter(settings, spec.key, *text); !applied)
            return std::unexpected("field '" + std::string(spec.key) + "': " + applied.error());
    }
    for (auto it = parameters.begin(); it != parameters.end(); ++it) {
        if (!findParameter(it.key().toStdString()))
            return std::unexpected("field '" + it.key().toStdString() + "': not a StereoAvoid parameter");
    }
    if (auto valid = settings.matcher.validate(); !valid)
        return std::unexpected(valid.error());
    return settings;
}

QJsonObject cameraSettingsToJson(const CameraSettings &camera)
{
    QJsonObject json;
    for (const CameraFeature feature : kCameraFeatures) {
        if (const auto &value = camera[feature])
            json.insert(qs(toString(feature)), QString::fromStdString(formatCameraFeatureValue(feature, *value)));
    }
    return json;
}

std::expected<CameraSettings, std::string> cameraSettingsFromJson(const QJsonValue &json, const CameraSettings &base)
{
    if (!json.isObject())
        return std::unexpected(std::string("field 'camera': expected an object such as {\"exposure\": \"auto\"}"));
    CameraSettings camera = base;
    const QJsonObject object = json.toObject();
    for (auto it = object.begin(); it != object.end(); ++it) {
        const std::string key = it.key().toStdString();
        const std::string field = "field 'camera." + key + "': ";
        const auto feature = cameraFeatureNamed(key);
        if (!feature)
            return std::unexpected(field + "not a camera setting; allowed: exposure, gain, shutter, white-balance");
        std::string text;
        if (it.value().isString())
            text = it.value().toString().toStdString();
        else if (it.value().isDouble() && *feature != CameraFeature::WhiteBalance)
            text = formatCameraFeatureValue(*feature, {false, it.value().toDouble(), 0.0});
        else
            return std::unexpected(field + "is not a text; allowed: " + std::string(allowedCameraFeatureValues(*feature)));
        auto value = parseCameraFeatureValue(*feature, text);
        if (!value)
            return std::unexpected(field + value.error());
        camera[*feature] = *value;
    }
    return camera;
}

} // namespace stereoavoid
