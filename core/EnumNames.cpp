#include "core/Direction.h"
#include "core/DecisionParameters.h"
#include "core/MatcherParameters.h"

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

constexpr std::array<std::pair<MatcherKind, std::string_view>, 3> kMatchers{{
    {MatcherKind::BlockMatching, "bm"},
    {MatcherKind::SemiGlobal, "sgbm"},
    {MatcherKind::Sad, "sad"},
}};

constexpr std::array<std::pair<PreFilter, std::string_view>, 2> kPreFilters{{
    {PreFilter::NormalizedResponse, "normalized"},
    {PreFilter::XSobel, "xsobel"},
}};

constexpr std::array<std::pair<SemiGlobalMode, std::string_view>, 4> kModes{{
    {SemiGlobalMode::Sgbm, "sgbm"},
    {SemiGlobalMode::FullDp, "hh"},
    {SemiGlobalMode::Sgbm3Way, "sgbm3way"},
    {SemiGlobalMode::Hh4, "hh4"},
}};

} // namespace

std::string_view toString(MatcherKind kind) { return nameOf(kMatchers, kind); }
std::optional<MatcherKind> matcherKindFromString(std::string_view text) { return lookup(kMatchers, text); }
std::string_view toString(PreFilter filter) { return nameOf(kPreFilters, filter); }
std::optional<PreFilter> preFilterFromString(std::string_view text) { return lookup(kPreFilters, text); }
std::string_view toString(SemiGlobalMode mode) { return nameOf(kModes, mode); }
std::optional<SemiGlobalMode> semiGlobalModeFromString(std::string_view text) { return lookup(kModes, text); }

std::string_view toString(Direction direction) { return nameOf(kDirections, direction); }
std::optional<Direction> directionFromString(std::string_view text) { return lookup(kDirections, text); }

std::string_view toString(DecisionMethod method) { return nameOf(kMethods, method); }
std::optional<DecisionMethod> decisionMethodFromString(std::string_view text) { return lookup(kMethods, text); }

std::string_view toString(InvalidPolicy policy) { return nameOf(kPolicies, policy); }
std::optional<InvalidPolicy> invalidPolicyFromString(std::string_view text) { return lookup(kPolicies, text); }

} // namespace stereoavoid
