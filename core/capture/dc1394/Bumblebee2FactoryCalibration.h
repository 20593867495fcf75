#pragma once

#include "core/capture/dc1394/Dc1394Bus.h"

#include <string>

namespace stereoavoid {

struct Bumblebee2FactoryCalibration {
    std::string text; // the Triclops .cal text; empty when the camera holds none
    std::string file; // where it was saved; empty when there was nothing to save or saving failed
};

// Reads the Triclops calibration Point Grey stores in the open camera and saves it as
// bumblebee2-GUID.cal in `folder` (empty: the user's cache folder). A calibration that is missing
// or unreadable is only logged: the user may bring one of their own.
Bumblebee2FactoryCalibration loadFactoryCalibration(Dc1394Bus &bus, const std::string &guidText,
                                                    const std::string &folder);

} // namespace stereoavoid
