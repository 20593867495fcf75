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

// A simulated frame's truth (SPEC 4c): where the robot was, and what the three methods say on
// the exact disparity with the same settings.
struct SimulationReport {
    double x = 0.0;
    double y = 0.0;
    double headingDeg = 0.0;
    int collisions = 0;
    Decisions groundTruth;
};

// What one processed frame tells its consumers: the headless JSON line, reports, the stream.
struct FrameReport {
    long long frame = 0;
    std::string source; // where the frame came from (a file name, a camera)
    int downscale = 1;  // the factor the frame was processed at: its pixels are 1/downscale of the camera's
    DecisionParameters parameters;
    FrameDecision decision;
    std::vector<std::pair<std::string, double>> timingsMs; // stage name, milliseconds
    std::optional<StereoCalibration> calibration;          // distances beside pixels when known
    std::vector<std::string> warnings;                     // a map that makes no sense, and why
    std::optional<SimulationReport> simulation;            // a simulated source's frames only
};

// The SPEC's JSON object (section 5). A mean that is not a number (policy exclude with no valid
// pixel) is written as null. With a calibration, distances come beside pixels: the threshold as
// a distance, and per window the distance of its mean disparity.
QJsonObject toJson(const FrameReport &report);

} // namespace stereoavoid
