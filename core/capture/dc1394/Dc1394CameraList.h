#pragma once

#include "core/capture/CameraControls.h"
#include "core/capture/dc1394/Dc1394Bus.h"

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// Every camera on the IEEE-1394 bus, Bumblebee2 or not (the model says which), each with the
// spec `--source` takes ("dc1394:00b09d0100a1b2c3"). A bus without cameras gives an empty list;
// an error only when libdc1394 could not look.
std::expected<std::vector<CameraListing>, std::string> listDc1394Cameras(Dc1394Bus &bus);
// The same on the real bus (LibDc1394Bus), for --list-cameras and the window's camera picker.
std::expected<std::vector<CameraListing>, std::string> listDc1394Cameras();

// "00b09d0100a1b2c3 (Point Grey Research Bumblebee2 BB2-08S2C)", for messages.
std::string describeDc1394Camera(const Dc1394CameraId &id);

// The camera to open: the one with `guid`, or else the only Bumblebee2 on the bus. The error
// lists what is there, so that the user can pick with dc1394:GUID.
std::expected<Dc1394CameraId, std::string> chooseBumblebee2(const std::vector<Dc1394CameraId> &cameras,
                                                             std::optional<std::uint64_t> guid);

std::string noDc1394CameraMessage();

} // namespace stereoavoid
