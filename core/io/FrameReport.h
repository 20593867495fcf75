#pragma once

#include "core/decision/Decision.h"
#include "core/decision/DecisionParameters.h"
#include "core/calibration/StereoCalibration.h"

#include <QJsonObject>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stereoavoid {

// What one processed frame tells its consumers: the headless JSON line, reports, the stream.
struct FrameReport {
    long long frame = 0;
    std::string source; // where the frame came from (a file name, a camera)
    DecisionParameters parameters;
    FrameDecision decision;
    std::vector<std::pair<std::string, double>> timingsMs; // stage name, milliseconds
    std::optional<StereoCalibration> calibration;          // distances beside pixels when known
    std::vector<std::string> warnings;                     // a map that makes no sense, and why
};

// The SPEC's JSON object (section 5). A mean that is not a number (policy exclude with no valid
// pixel) is written as null. With a calibration, distances come beside pixels: the threshold as
// a distance, and per window the distance of its mean disparity.
QJsonObject toJson(const FrameReport &report);

} // namespace stereoavoid
