#pragma once

#include "core/settings/Settings.h"

#include <expected>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace stereoavoid {

enum class ParameterKind {
    Integer,  // a whole number in [minimum, maximum], a multiple of `multipleOf`
    Real,     // a number in [minimum, maximum] (or (minimum, maximum] when minimumExclusive)
    Choice,   // one of `choices`
    Fractions // "TOP,BOTTOM", fractions of the image height with TOP < BOTTOM
};

using ParameterValue = std::variant<double, Band, std::string>;

// One row of the parameter table: it drives the command line, validation, profiles and the
// tuning panel, so that all of them agree on names, ranges and help.
struct ParameterSpec {
    std::string_view key;   // command-line option and profile field
    std::string_view label; // for people
    std::string_view group; // "decision", "input", "stereo"
    ParameterKind kind = ParameterKind::Real;
    double minimum = 0.0;
    double maximum = 0.0;
    bool minimumExclusive = false;
    int multipleOf = 1;
    bool odd = false;
    // A number that may be left unset (the camera's mount): read gives NaN then, and a profile
    // leaves it out.
    bool optional = false;
    std::vector<std::string_view> choices;
    std::string_view unit;
    std::string_view help;
    std::function<ParameterValue(const Settings &)> read;
    std::function<void(Settings &, const ParameterValue &)> write;

    // The allowed values in words, for messages and --help.
    std::string allowed() const;
    // Parses and range-checks text; the error says what is wrong and what is allowed.
    std::expected<ParameterValue, std::string> parse(std::string_view text) const;
    std::string format(const ParameterValue &value) const;
};

std::span<const ParameterSpec> parameterTable();
const ParameterSpec *findParameter(std::string_view key);

// Parses text for the named parameter and stores it; on error nothing changes.
std::expected<void, std::string> applyParameter(Settings &settings, std::string_view key, std::string_view text);

} // namespace stereoavoid
