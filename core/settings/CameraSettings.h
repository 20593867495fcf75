#pragma once

#include <expected>
#include <optional>
#include <string>
#include <string_view>

namespace stereoavoid {

// The camera settings an operator tunes in the field beside T and r (--exposure, --gain,
// --shutter, --white-balance), for the sources that have them: a Bumblebee2 through libdc1394
// features, a V4L2 camera through the controls OpenCV exposes. Files and recordings have none.
//
// Plain values, here in settings because profiles carry them (settings sits below capture);
// core/capture/CameraControls.h adds what a camera reports and how it is set.
enum class CameraFeature { Exposure, Gain, Shutter, WhiteBalance };
inline constexpr CameraFeature kCameraFeatures[] = {CameraFeature::Exposure, CameraFeature::Gain,
                                                    CameraFeature::Shutter, CameraFeature::WhiteBalance};
std::string_view toString(CameraFeature feature); // "exposure", "gain", "shutter", "white-balance"
// The feature whose toString() is `name`, if any.
std::optional<CameraFeature> cameraFeatureNamed(std::string_view name);

// What to set: the camera's own automatic mode, or a value in the camera's own units and range
// (white balance: two values, U/B and V/R).
struct CameraFeatureValue {
    bool automatic = true;
    double value = 0.0;
    double value2 = 0.0; // white balance only
    bool operator==(const CameraFeatureValue &) const = default;
};

// Settings carried by the command line and profiles: only the features given are set.
struct CameraSettings {
    std::optional<CameraFeatureValue> exposure, gain, shutter, whiteBalance;
    std::optional<CameraFeatureValue> &operator[](CameraFeature feature);
    const std::optional<CameraFeatureValue> &operator[](CameraFeature feature) const;
    bool empty() const { return !exposure && !gain && !shutter && !whiteBalance; }
    bool operator==(const CameraSettings &) const = default;
};

// "auto", "250", "auto" or "512,640" for white balance: the command line's and profiles' text.
// The error says what is wrong and what is allowed, without the option's name (the caller
// prefixes "--exposure: " or the profile's field).
std::expected<CameraFeatureValue, std::string> parseCameraFeatureValue(CameraFeature feature, std::string_view text);
std::string formatCameraFeatureValue(CameraFeature feature, const CameraFeatureValue &value);
// What parseCameraFeatureValue accepts, in words: "auto or a number in the camera's own units".
std::string_view allowedCameraFeatureValues(CameraFeature feature);

} // namespace stereoavoid
