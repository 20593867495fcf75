#pragma once

#include "core/decision/FloorModel.h"
#include "core/disparity/DisparityMap.h"

#include <QImage>

namespace stereoavoid {

// Format_Alpha8 masks of a map at its size, for the views' tints: 255 where the pixel is above T
// and not floor (floor is never above T, SPEC 4b), and where it is floor (null without a floor).
struct DecisionMasks {
    QImage above;
    QImage floor;
};

DecisionMasks decisionMasks(const DisparityMap &map, double threshold, const FloorProfile &floor);

} // namespace stereoavoid
