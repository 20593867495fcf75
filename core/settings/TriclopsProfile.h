#pragma once

#include "core/calibration/triclops/TriclopsFile.h"
#include "core/settings/Settings.h"

namespace stereoavoid {

// The stored stereo settings as our matcher settings, on top of `base`: SAD block matching (ours,
// or StereoBM when `base` has it), the search range from the stored disparities (rounded up to a
// multiple of 16 so that it still reaches the largest one), the correlation mask as the block
// size (made odd), edge correlation as the x-Sobel pre-filter. Triclops' values are pixels at its processing resolution; give the
// width of the frames to be matched to scale them to it (0: keep the processing resolution's).
// Validation thresholds are left as in `base`: Triclops defines them differently.
Settings triclopsProfile(const TriclopsCalibration &calibration, const Settings &base, int frameWidth = 0);

} // namespace stereoavoid
