#include "core/Direction.h"
#include "core/DecisionParameters.h"

#include <array>
#include <utility>

namespace stereoavoid {

namespace {

template <typename Enum, std::size_t N>
std::optional<Enum> lookup(const std::array<std::pair<Enum, std::string_view>, N> &names,
                           std::string_view text)
{
    for (const auto &[value, name] : names) {
        if (name == text)
            return value;
    }
    return std::nullopt;
}

template <typename Enum, std::size_t N>
std::string_view nameOf(const std::array<std::pair<Enum, std::string_view>, N> &names, Enum value)
{
    for (const auto &[candidate, name] : names) {
        if (candidate == value)
            return name;
    }
    return "unknown";
}

constexpr std::array<std::pair<Direction, std::string_view>, 4> kDirections{{
    {Direction::Forward, "forward"},
    {Direction::Left, "left"},
    {Direction::Right, "right"},
    {Direction::Rotate, "rotate"},
}};

constexpr std::array<std::pair<DecisionMethod, std::string_view>, 3> kMethods{{
    {DecisionMethod::Mean, "mean"},
    {DecisionMethod::Threshold, "threshold"},
    {DecisionMethod::Multi, "multi"},
}};

constexpr std::array<std::pair<InvalidPolicy, std::string_view>, 3> kPolicies{{
    {InvalidPolicy::Zero, "zero"},
    {InvalidPolicy::Exclude, "exclude"},
    {InvalidPolicy::Obstacle, "obstacle"},
}};

} // namespace

std::string_view toString(Direction direction) { return nameOf(kDirections, direction); }
std::optional<Direction> directionFromString(std::string_view text) { return lookup(kDirections, text); }

std::string_view toString(DecisionMethod method) { return nameOf(kMethods, method); }
std::optional<DecisionMethod> decisionMethodFromString(std::string_view text) { return lookup(kMethods, text); }

std::string_view toString(InvalidPolicy policy) { return nameOf(kPolicies, policy); }
std::optional<InvalidPolicy> invalidPolicyFromString(std::string_view text) { return lookup(kPolicies, text); }

} // namespace stereoavoid
