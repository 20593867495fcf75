#pragma once

namespace stereoavoid {

// Exit status of stereo-avoid (SPEC section 5).
enum ExitCode : int {
    ExitDone = 0,
    ExitBadUsage = 2, // unknown option, value out of range
    ExitBadInput = 3, // missing or unreadable file, not an image, mismatched input
};

} // namespace stereoavoid
