// A disparity map file (8- or 16-bit PNG/PGM, float PFM), as --disparity reads it, and what the
// program computes on it: window statistics and decisions under every invalid policy, the floor
// fit, histograms, the nearest obstacle and the map's health.

#include "core/decision/Decision.h"
#include "core/decision/MapHealth.h"
#include "core/decision/NearestObstacle.h"
#include "core/decision/WindowHistogram.h"
#include "core/disparity/DisparityReader.h"
#include "core/pipeline/FrameAnalyzer.h"

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <span>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    // Middlebury's maps store d x 4 (Teddy) with 0 unknown; the scale must not matter for safety.
    auto map = decodeDisparityMap(std::span(data, size), "fuzz.png", DisparityEncoding{4.0, 0.0});
    if (!map)
        return 0;
    // A disparity is never negative (the left image is the reference): such a pixel must be read
    // as unknown, not counted as a valid near-zero or far reading.
    double smallest = 0.0;
    cv::minMaxIdx(map->pixels, &smallest, nullptr, nullptr, nullptr, map->validMask());
    if (smallest < 0.0) {
        std::fprintf(stderr, "a negative disparity (%g) is counted as valid\n", smallest);
        std::abort();
    }

    FrameResult frame;
    frame.disparity = *map;
    frame.floorGeometry = FloorGeometry{500.0, 0.12, map->height() / 2.0};
    for (const InvalidPolicy policy : {InvalidPolicy::Zero, InvalidPolicy::Exclude, InvalidPolicy::Obstacle}) {
        for (const GroundMode ground : {GroundMode::Off, GroundMode::Model, GroundMode::Fit}) {
            DecisionParameters parameters;
            parameters.invalid = policy;
            parameters.ground.mode = ground;
            parameters.ground.heightM = 0.4;
            parameters.ground.pitchDeg = 10.0;
            const FrameResult decided = FrameAnalyzer().decideAgain(frame, parameters);
            (void)decided;
        }
    }

    const DecisionParameters parameters;
    const FrameDecision decision = evaluate(*map, parameters);
    (void)computeWindowHistograms(*map, decision.stats, parameters.maxDisparity);
    for (int window = 0; window < kWindowCount; ++window)
        (void)nearestObstacleDisparity(*map, decision.stats, window);
    MapHealth health;
    (void)health.update(decision.stats);
    return 0;
}
