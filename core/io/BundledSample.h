#pragma once

#include <expected>
#include <string>

namespace stereoavoid {

// Samples compiled into the program, so that it runs on a fresh machine with no data at all.
struct BundledSample {
    // The five raw Bumblebee2 scene pairs and their calibration (stereo.yaml), unpacked into a
    // folder that lives as long as the program. The scenes are NAME_left.jpg / NAME_right.jpg.
    static std::expected<std::string, std::string> bumblebeeFolder();
};

} // namespace stereoavoid
