#include "core/decision/DecisionParameters.h"

#include "core/base/EnumNames.h"

namespace stereoavoid {

namespace {

constexpr EnumNameTable<DecisionMethod, 3> kMethods{{
    {DecisionMethod::Mean, "mean"},
    {DecisionMethod::Threshold, "threshold"},
    {DecisionMethod::Multi, "multi"},
}};

constexpr EnumNameTable<InvalidPolicy, 3> kPolicies{{
    {InvalidPolicy::Zero, "zero"},
    {InvalidPolicy::Exclude, "exclude"},
    {InvalidPolicy::Obstacle, "obstacle"},
}};

} // namespace

std::string_view toString(DecisionMethod method) { return nameOfEnum(kMethods, method); }
std::optional<DecisionMethod> decisionMethodFromString(std::string_view text) { return enumFromName(kMethods, text); }

std::string_view toString(InvalidPolicy policy) { return nameOfEnum(kPolicies, policy); }
std::optional<InvalidPolicy> invalidPolicyFromString(std::string_view text) { return enumFromName(kPolicies, text); }

} // namespace stereoavoid
