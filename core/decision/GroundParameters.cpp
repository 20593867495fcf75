#include "core/decision/GroundParameters.h"

#include "core/base/EnumNames.h"

namespace stereoavoid {

namespace {

constexpr EnumNameTable<GroundMode, 3> kModes{{
    {GroundMode::Off, "off"},
    {GroundMode::Model, "model"},
    {GroundMode::Fit, "fit"},
}};

} // namespace

std::optional<CameraMount> GroundParameters::mount() const
{
    if (!heightM || !pitchDeg)
        return std::nullopt;
    return CameraMount{*heightM, *pitchDeg};
}

std::optional<CameraMount> resolveMount(const GroundParameters &parameters, const std::optional<CameraMount> &ofSource)
{
    const std::optional<double> height = parameters.heightM ? parameters.heightM
                                         : ofSource       ? std::optional(ofSource->heightM)
                                                          : std::nullopt;
    const std::optional<double> pitch = parameters.pitchDeg ? parameters.pitchDeg
                                        : ofSource        ? std::optional(ofSource->pitchDeg)
                                                          : std::nullopt;
    if (!height || !pitch)
        return std::nullopt;
    return CameraMount{*height, *pitch};
}

std::string_view toString(GroundMode mode) { return nameOfEnum(kModes, mode); }
std::optional<GroundMode> groundModeFromString(std::string_view text) { return enumFromName(kModes, text); }

} // namespace stereoavoid
