#include "core/settings/SettingsCheck.h"

#include "core/decision/WindowStats.h"

#include <cmath>
#include <cstdio>

namespace stereoavoid {

namespace {

std::string number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

} // namespace

std::string optionName(std::string_view key)
{
    return "--" + std::string(key);
}

std::expected<void, std::string> checkReachable(const Settings &settings, int processedHeight, const SettingName &name)
{
    const SearchRange &range = settings.matcher.range;
    const double dmax = range.maxDisparity();
    const double t = settings.decision.threshold;
    if (!(t < dmax))
        return std::unexpected(name("threshold") + ": T = " + number(t) + " px can never be exceeded: the search range is "
                               + std::to_string(range.minDisparity) + ".." + std::to_string(range.maxDisparity())
                               + " px (" + name("min-disparity") + " " + std::to_string(range.minDisparity) + ", "
                               + name("num-disparities") + " " + std::to_string(range.numDisparities)
                               + "), so T must be below " + number(dmax) + " px (at most " + number(dmax - 1)
                               + " px in whole pixels)");
    if (processedHeight > 0) {
        const Band &band = settings.decision.band;
        const RowRange rows = rowsOfBand(band, processedHeight);
        if (rows.count() <= 0)
            return std::unexpected(name("band") + ": " + number(band.top) + "," + number(band.bottom)
                                   + " holds no row of the " + std::to_string(processedHeight)
                                   + "-row processed image (rows " + std::to_string(rows.top) + " to "
                                   + std::to_string(rows.bottom) + "); allowed: TOP,BOTTOM with at least one row between");
    }
    return {};
}

std::expected<void, std::string> checkGround(const Settings &settings, bool calibrated,
                                             const std::optional<CameraMount> &sourceMount, const SettingName &name)
{
    return checkGround(settings.decision.ground, calibrated, sourceMount, name);
}

std::expected<void, std::string> checkGround(const GroundParameters &ground, bool calibrated,
                                             const std::optional<CameraMount> &sourceMount, const SettingName &name)
{
    if (ground.mode == GroundMode::Off)
        return {};
    const std::string mode = name("ground") + " " + std::string(toString(ground.mode));
    if (!ground.heightM && !sourceMount)
        return std::unexpected(mode + " needs the camera's mount: " + name("camera-height")
                               + " (metres above the floor) is not given");
    if (!ground.pitchDeg && !sourceMount)
        return std::unexpected(mode + " needs the camera's mount: " + name("camera-pitch")
                               + " (degrees, down positive) is not given");
    if (!calibrated)
        return std::unexpected(mode + " needs a calibration (--calibration FILE): the floor's disparity depends on "
                               "the focal length, the baseline and the principal row");
    return {};
}

} // namespace stereoavoid
