#pragma once

#include "core/calibration/CalibrationSession.h"
#include "core/calibration/StereoCalibrator.h"
#include "core/io/StereoPairListing.h"

#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

// Reads, detects and calibrates. A board size that is found in no pair at all is an error that
// says so, and suggests the size that would have matched (ROWSxCOLS, or the squares counted
// instead of the inner corners) when there is one.
std::expected<CalibrationOutcome, std::string> calibrateStereo(const std::vector<StereoPairFiles> &pairs,
                                                               const ChessboardSpec &board);
// The same on the pairs of a folder (listStereoPairs' layouts).
std::expected<CalibrationOutcome, std::string> calibrateFolder(const std::string &folder, const ChessboardSpec &board);

// Adds a folder's pairs (listStereoPairs' layouts) to a session, which reads them with readImage
// on its worker; the number added, or why none was (no pairs, a partner missing).
std::expected<int, std::string> addFolderPairs(CalibrationSession &session, const std::string &folder);

} // namespace stereoavoid
