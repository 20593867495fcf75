#pragma once

#include "core/decision/Direction.h"
#include "core/decision/SuggestionStabilizer.h"

namespace stereoavoid {

// One frame's suggestion, for a source whose robot it moves.
struct DriveCommand {
    long long sequence = 0;           // the frame it was decided on
    Direction suggestion = Direction::Stop; // raw: the drive applies `hold` in its own time
    StabilizerOptions hold;
    bool operatorStop = false;        // the operator's STOP stops a simulated robot too
};

// Implemented by sources that close the loop (a simulated course): the suggestion decided on a
// frame moves the robot before the next frame is taken. Thread-safe.
class RobotDrive
{
public:
    virtual ~RobotDrive() = default;
    // Once per frame; a second command for a frame already driven (a re-decision) is ignored.
    virtual void drive(const DriveCommand &command) = 0;
    // Back to the start, counters cleared.
    virtual void resetRobot() = 0;
};

} // namespace stereoavoid
