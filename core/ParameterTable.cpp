#include "core/ParameterTable.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace stereoavoid {

namespace {

std::string number(double value)
{
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::expected<double, std::string> parseNumber(std::string_view text)
{
    double value = 0.0;
    const char *end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        return std::unexpected("'" + std::string(text) + "' is not a number");
    return value;
}

std::vector<ParameterSpec> makeTable()
{
    std::vector<ParameterSpec> table;
    const auto real = [](const ParameterValue &v) { return std::get<double>(v); };
    const auto text = [](const ParameterValue &v) { return std::get<std::string>(v); };

    {
        ParameterSpec p;
        p.key = "method";
        p.label = "Decision method";
        p.group = "decision";
        p.kind = ParameterKind::Choice;
        p.choices = {"mean", "threshold", "multi"};
        p.help = "mean: the window with the smallest mean disparity; threshold: forward unless the "
                 "center has too many pixels above T, then the side with the smaller mean; multi: "
                 "the window with the fewest pixels above T, or turn around if all are blocked";
        p.read = [](const Settings &s) { return ParameterValue(std::string(toString(s.decision.method))); };
        p.write = [text](Settings &s, const ParameterValue &v) {
            s.decision.method = *decisionMethodFromString(text(v));
        };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "threshold";
        p.label = "Threshold T";
        p.group = "decision";
        p.kind = ParameterKind::Real;
        p.minimum = 0.0;
        p.maximum = 1024.0;
        p.unit = "px";
        p.help = "disparity above which a pixel counts as a near obstacle (120 px is about 0.5 m "
                 "for a Bumblebee2 at 640x480)";
        p.read = [](const Settings &s) { return ParameterValue(s.decision.threshold); };
        p.write = [real](Settings &s, const ParameterValue &v) { s.decision.threshold = real(v); };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "rate";
        p.label = "Rate r";
        p.group = "decision";
        p.kind = ParameterKind::Real;
        p.minimum = 0.0;
        p.maximum = 1.0;
        p.help = "fraction of a window's pixels above T at which the window counts as blocked";
        p.read = [](const Settings &s) { return ParameterValue(s.decision.rate); };
        p.write = [real](Settings &s, const ParameterValue &v) { s.decision.rate = real(v); };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "invalid";
        p.label = "Invalid pixels";
        p.group = "decision";
        p.kind = ParameterKind::Choice;
        p.choices = {"zero", "exclude", "obstacle"};
        p.help = "zero: count as disparity 0 (as the paper); exclude: leave out of means and rates; "
                 "obstacle: count as the largest disparity of the search range";
        p.read = [](const Settings &s) { return ParameterValue(std::string(toString(s.decision.invalid))); };
        p.write = [text](Settings &s, const ParameterValue &v) {
            s.decision.invalid = *invalidPolicyFromString(text(v));
        };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "band";
        p.label = "Row band";
        p.group = "decision";
        p.kind = ParameterKind::Fractions;
        p.minimum = 0.0;
        p.maximum = 1.0;
        p.help = "rows used for the statistics as TOP,BOTTOM fractions of the height, rounded down "
                 "to whole rows";
        p.read = [](const Settings &s) { return ParameterValue(s.decision.band); };
        p.write = [](Settings &s, const ParameterValue &v) { s.decision.band = std::get<Band>(v); };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "disparity-scale";
        p.label = "Disparity scale";
        p.group = "input";
        p.kind = ParameterKind::Real;
        p.minimum = 0.0;
        p.minimumExclusive = true;
        p.maximum = 65536.0;
        p.help = "a map file's stored value divided by this is the disparity in pixels";
        p.read = [](const Settings &s) { return ParameterValue(s.disparityEncoding.scale); };
        p.write = [real](Settings &s, const ParameterValue &v) { s.disparityEncoding.scale = real(v); };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "disparity-invalid";
        p.label = "Invalid stored value";
        p.group = "input";
        p.kind = ParameterKind::Real;
        p.minimum = -1e9;
        p.maximum = 1e9;
        p.help = "the stored value that means no disparity (NaN and infinity always do)";
        p.read = [](const Settings &s) { return ParameterValue(s.disparityEncoding.invalidValue); };
        p.write = [real](Settings &s, const ParameterValue &v) { s.disparityEncoding.invalidValue = real(v); };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "min-disparity";
        p.label = "Minimum disparity";
        p.group = "stereo";
        p.kind = ParameterKind::Integer;
        p.minimum = -1024;
        p.maximum = 1024;
        p.unit = "px";
        p.help = "smallest disparity searched";
        p.read = [](const Settings &s) { return ParameterValue(double(s.searchRange.minDisparity)); };
        p.write = [real](Settings &s, const ParameterValue &v) {
            s.searchRange.minDisparity = static_cast<int>(real(v));
        };
        table.push_back(std::move(p));
    }
    {
        ParameterSpec p;
        p.key = "num-disparities";
        p.label = "Number of disparities";
        p.group = "stereo";
        p.kind = ParameterKind::Integer;
        p.minimum = 16;
        p.maximum = 1024;
        p.multipleOf = 16;
        p.unit = "px";
        p.help = "size of the disparity search range; the leftmost min + num columns are blind to "
                 "OpenCV's matchers";
        p.read = [](const Settings &s) { return ParameterValue(double(s.searchRange.numDisparities)); };
        p.write = [real](Settings &s, const ParameterValue &v) {
            s.searchRange.numDisparities = static_cast<int>(real(v));
        };
        table.push_back(std::move(p));
    }
    return table;
}

} // namespace

std::string ParameterSpec::allowed() const
{
    switch (kind) {
    case ParameterKind::Integer:
        return "a whole number from " + number(minimum) + " to " + number(maximum)
            + (multipleOf > 1 ? ", a multiple of " + std::to_string(multipleOf) : "");
    case ParameterKind::Real:
        if (minimumExclusive)
            return "a number greater than " + number(minimum) + " and at most " + number(maximum);
        return "a number from " + number(minimum) + " to " + number(maximum);
    case ParameterKind::Choice: {
        std::string list;
        for (std::size_t i = 0; i < choices.size(); ++i)
            list += (i ? (i + 1 == choices.size() ? " or " : ", ") : "") + std::string(choices[i]);
        return list;
    }
    case ParameterKind::Fractions:
        return "TOP,BOTTOM with 0 <= TOP < BOTTOM <= 1";
    }
    return {};
}

std::expected<ParameterValue, std::string> ParameterSpec::parse(std::string_view text) const
{
    const auto outOfRange = [&](std::string_view what) {
        return std::unexpected(std::string(what) + " is out of range; allowed: " + allowed());
    };
    switch (kind) {
    case ParameterKind::Integer:
    case ParameterKind::Real: {
        const auto value = parseNumber(text);
        if (!value)
            return std::unexpected(value.error() + "; allowed: " + allowed());
        const bool belowMinimum = minimumExclusive ? *value <= minimum : *value < minimum;
        if (belowMinimum || *value > maximum)
            return outOfRange(text);
        if (kind == ParameterKind::Integer) {
            if (*value != std::floor(*value))
                return std::unexpected("'" + std::string(text) + "' is not a whole number; allowed: " + allowed());
            if (static_cast<long long>(*value) % multipleOf != 0)
                return std::unexpected(std::string(text) + " is not a multiple of "
                                       + std::to_string(multipleOf) + "; allowed: " + allowed());
        }
        return ParameterValue(*value);
    }
    case ParameterKind::Choice:
        for (std::string_view choice : choices) {
            if (choice == text)
                return ParameterValue(std::string(text));
        }
        return std::unexpected("'" + std::string(text) + "' is not a valid choice; allowed: " + allowed());
    case ParameterKind::Fractions: {
        const auto comma = text.find(',');
        if (comma == std::string_view::npos)
            return std::unexpected("'" + std::string(text) + "' is not a pair; allowed: " + allowed());
        const auto top = parseNumber(text.substr(0, comma));
        const auto bottom = parseNumber(text.substr(comma + 1));
        if (!top || !bottom)
            return std::unexpected((top ? bottom.error() : top.error()) + "; allowed: " + allowed());
        if (*top < minimum || *bottom > maximum || !(*top < *bottom))
            return outOfRange(text);
        return ParameterValue(Band{*top, *bottom});
    }
    }
    return std::unexpected("unknown parameter kind");
}

std::string ParameterSpec::format(const ParameterValue &value) const
{
    if (const auto *real = std::get_if<double>(&value))
        return number(*real);
    if (const auto *band = std::get_if<Band>(&value))
        return number(band->top) + "," + number(band->bottom);
    return std::get<std::string>(value);
}

std::span<const ParameterSpec> parameterTable()
{
    static const std::vector<ParameterSpec> table = makeTable();
    return table;
}

const ParameterSpec *findParameter(std::string_view key)
{
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.key == key)
            return &spec;
    }
    return nullptr;
}

std::expected<void, std::string> applyParameter(Settings &settings, std::string_view key, std::string_view text)
{
    const ParameterSpec *spec = findParameter(key);
    if (!spec)
        return std::unexpected("unknown parameter '" + std::string(key) + "'");
    auto value = spec->parse(text);
    if (!value)
        return std::unexpected(value.error());
    spec->write(settings, *value);
    return {};
}

} // namespace stereoavoid
