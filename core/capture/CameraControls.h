#pragma once

#include "core/settings/CameraSettings.h"

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stereoavoid {

// CameraFeature, CameraFeatureValue, CameraSettings and their texts are plain values in
// core/settings/CameraSettings.h, because profiles carry them and settings sits below capture.

// One feature as the camera reports it.
struct CameraFeatureState {
    CameraFeature feature = CameraFeature::Exposure;
    bool available = false;
    std::string unavailableReason;  // why not, when not ("this camera has no shutter control")
    bool hasAuto = false;
    bool hasManual = false;
    double minimum = 0.0;           // the camera's own range
    double maximum = 0.0;
    std::string unit;               // "" for raw register units; "dB", "s", "EV" for absolute ones
    CameraFeatureValue current;
};

// Implemented by sources that have controls. Thread-safe: called from the window's thread
// while another thread grabs.
class CameraControls
{
public:
    virtual ~CameraControls() = default;
    // Read from the camera now.
    virtual std::vector<CameraFeatureState> cameraFeatures() = 0;
    // A value outside the camera's range, or a feature it lacks, is refused with a message that
    // names the feature and the range; nothing is changed then.
    virtual std::expected<void, std::string> setCameraFeature(CameraFeature feature, const CameraFeatureValue &value) = 0;
};

// Whether `value` can be set on the feature `state` describes: available, the mode it has, inside
// its range. The error names the feature and says what is allowed ("exposure 5000 is outside the
// camera's range 1 to 2047"). For CameraControls implementations to refuse before touching the camera.
std::expected<void, std::string> checkCameraFeatureValue(const CameraFeatureState &state, const CameraFeatureValue &value);

// Sets every feature that `settings` gives, in kCameraFeatures order, and stops at the first
// refusal, whose message is prefixed with the option ("--gain: ..."). Features set before it stay set.
std::expected<void, std::string> applyCameraSettings(CameraControls &controls, const CameraSettings &settings);

// One camera that --list-cameras lists and the window's camera picker offers.
struct CameraListing {
    std::string spec;   // what --source takes: "dc1394:00b09d0100a1b2c3", "v4l2:0"
    std::string guid;   // hexadecimal, for dc1394
    std::string model;
    std::string vendor;
};

} // namespace stereoavoid
