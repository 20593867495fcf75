#pragma once

#include "core/capture/CameraControls.h"
#include "core/capture/dc1394/Dc1394Bus.h"

namespace stereoavoid {

// The operator's camera controls on the IIDC features of the open camera: absolute values
// (exposure EV, gain dB, shutter s) where the camera has them, register units otherwise; white
// balance always in register units (U/B, V/R). `colourStream` is false for a MONO16 stream,
// where white balance means nothing.

std::string_view bumblebee2FeatureName(CameraFeature feature); // "exposure", ..., "white-balance"

// As the camera reports it now; a feature it lacks, or that cannot be read, comes back
// unavailable with the reason.
CameraFeatureState readBumblebee2Feature(Dc1394Bus &bus, CameraFeature feature, bool colourStream);

// Checks the value against the camera's modes and range first: a refusal names the feature and
// the range, and nothing is written then.
Dc1394Result<> setBumblebee2Feature(Dc1394Bus &bus, CameraFeature feature, const CameraFeatureValue &value,
                                    bool colourStream);

// Every feature the settings name, in the order of kCameraFeatures; the first refusal ends it.
Dc1394Result<> applyBumblebee2Settings(Dc1394Bus &bus, const CameraSettings &settings, bool colourStream);

// The settings' slot for a feature.
std::optional<CameraFeatureValue> &bumblebee2Setting(CameraSettings &settings, CameraFeature feature);

} // namespace stereoavoid
