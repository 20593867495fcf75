#include "core/settings/ParameterSweep.h"

#include "core/settings/ParameterTable.h"

#include <charconv>
#include <cmath>

namespace stereoavoid {

namespace {

std::vector<std::string_view> split(std::string_view text, char separator)
{
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const auto at = text.find(separator, start);
        parts.push_back(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
        if (at == std::string_view::npos)
            return parts;
        start = at + 1;
    }
}

std::optional<double> number(std::string_view text)
{
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

} // namespace

std::expected<SweepAxis, std::string> parseSweepAxis(std::string_view text)
{
    const auto equals = text.find('=');
    if (equals == std::string_view::npos)
        return std::unexpected("--sweep: '" + std::string(text) + "' is not NAME=FROM:TO:STEP or NAME=A,B,C");
    SweepAxis axis;
    axis.key = std::string(text.substr(0, equals));
    const std::string_view values = text.substr(equals + 1);
    const ParameterSpec *spec = findParameter(axis.key);
    // Decision and ground settings: they re-decide on a frame's map; the matcher's would match again.
    if (!spec || (spec->group != "decision" && spec->group != "ground") || spec->kind == ParameterKind::Fractions)
        return std::unexpected("--sweep: '" + axis.key + "' cannot be swept; allowed: threshold, rate, method, invalid, "
                               "min-known, fill, fill-max-run, ground, camera-height, camera-pitch, ground-tolerance");

    if (spec->kind == ParameterKind::Choice) {
        for (std::string_view v : split(values, ','))
            axis.values.emplace_back(v);
    } else {
        const auto parts = split(values, ':');
        const auto from = parts.size() == 3 ? number(parts[0]) : std::nullopt;
        const auto to = parts.size() == 3 ? number(parts[1]) : std::nullopt;
        const auto step = parts.size() == 3 ? number(parts[2]) : std::nullopt;
        if (!from || !to || !step || !(*step > 0) || *to < *from)
            return std::unexpected("--sweep: '" + std::string(text) + "' needs FROM:TO:STEP with FROM <= TO and STEP > 0");
        const long long count = static_cast<long long>(std::floor((*to - *from) / *step + 1e-9)) + 1;
        if (count > 1000)
            return std::unexpected("--sweep: '" + std::string(text) + "' has " + std::to_string(count)
                                   + " values; allowed: at most 1000");
        for (long long i = 0; i < count; ++i)
            axis.values.push_back(spec->format(ParameterValue(*from + double(i) * *step)));
    }
    for (const std::string &v : axis.values) {
        if (auto parsed = spec->parse(v); !parsed)
            return std::unexpected("--sweep: " + axis.key + "=" + v + ": " + parsed.error());
    }
    return axis;
}

std::expected<std::vector<SweepSetting>, std::string> expandSweep(const Settings &base, const std::vector<SweepAxis> &axes)
{
    std::vector<SweepSetting> settings{SweepSetting{"", base}};
    for (const SweepAxis &axis : axes) {
        std::vector<SweepSetting> next;
        for (const SweepSetting &s : settings) {
            for (const std::string &value : axis.values) {
                SweepSetting combined = s;
                if (auto applied = applyParameter(combined.settings, axis.key, value); !applied)
                    return std::unexpected("--sweep: " + axis.key + "=" + value + ": " + applied.error());
                combined.label += (combined.label.empty() ? "" : " ") + axis.key + "=" + value;
                next.push_back(std::move(combined));
            }
        }
        settings = std::move(next);
    }
    return settings;
}

} // namespace stereoavoid
