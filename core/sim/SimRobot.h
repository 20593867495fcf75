#pragma once

#include "core/decision/Direction.h"
#include "core/sim/Course.h"

#include <vector>

namespace stereoavoid {

// The simulated robot of SPEC 4c, one decision tick at a time: step() takes the acting suggestion
// (after hysteresis) and moves the robot's disc by the course's rules.
//
// - forward: speed / rate along the heading; left / right: first turn by turn_dps / rate
//   (left counter-clockwise), then move speed / (2 rate); stop: nothing.
// - rotate: turns counter-clockwise in place by turn_dps / rate per tick until 180 degrees are
//   done, the last tick turning what is left. While a rotation is under way the tick's suggestion
//   does not move the robot, whatever it is; a rotate suggested on the tick after one ends begins
//   the next.
// - A translation whose swept disc would overlap an object is not made (a turn before it is kept)
//   and counts one collision; a further collision counts only after a translation that was made,
//   so pushing against a wall for ten ticks is one collision.
// - The counters describe the acting suggestion, tick by tick: turnTicks() counts the ticks whose
//   suggestion was left or right, stopTicks() those whose suggestion was stop, flips() the changes
//   of suggestion between consecutive ticks, and a rotation under way makes a tick neither a turn
//   nor a stop tick (a stop suggested while the robot rotates is still a stop tick).
//   rotationsBegun() counts the rotations begun, not the rotate suggestions.
// - The run ends at the goal (the disc's centre within goal.radius_m, inclusive) or when the
//   time reaches time_limit_s; after that step() does nothing, so the results stay those of the end.
class SimRobot
{
public:
    explicit SimRobot(const Course &course);

    // One tick: time advances 1 / rate.
    void step(Direction acting);
    // Back to the start, every counter zero.
    void reset();

    const Pose2 &pose() const { return m_pose; } // heading in (-180, 180]
    int collisions() const { return m_collisions; }
    double pathM() const { return m_pathM; } // length of the translations made
    int turnTicks() const { return m_turnTicks; }
    int rotationsBegun() const { return m_rotationsBegun; }
    int stopTicks() const { return m_stopTicks; }
    int flips() const { return m_flips; }
    // flips / (time in minutes); 0 before the first tick.
    double flipsPerMinute() const;
    bool rotating() const { return m_rotationDoneDeg < kHalfTurnDeg; }
    bool reachedGoal() const { return m_reachedGoal; }
    double timeS() const; // ticks / rate, so that it does not drift
    int ticks() const { return m_ticks; }
    bool timeUp() const { return m_ticks >= m_tickLimit; }
    bool finished() const { return m_reachedGoal || timeUp(); }
    // The start, then the pose after every tick.
    const std::vector<Pose2> &path() const { return m_path; }
    // Where the robot stood when each counted collision happened.
    const std::vector<Pose2> &collisionPoses() const { return m_collisionPoses; }

    static constexpr double kHalfTurnDeg = 180.0;

private:
    void turn(double degrees);
    // Moves `distance` along the heading unless the swept disc would overlap an object.
    void translate(double distance);
    void updateGoal();

    Course m_course;
    int m_tickLimit = 0;

    Pose2 m_pose;
    double m_rotationStartDeg = 0;
    double m_rotationDoneDeg = kHalfTurnDeg; // kHalfTurnDeg: no rotation under way
    bool m_collisionArmed = true;            // a blocked translation counts a collision
    bool m_reachedGoal = false;
    int m_ticks = 0;
    int m_collisions = 0;
    double m_pathM = 0;
    int m_turnTicks = 0;
    int m_rotationsBegun = 0;
    int m_stopTicks = 0;
    int m_flips = 0;
    bool m_hasLast = false;
    Direction m_last = Direction::Stop;
    std::vector<Pose2> m_path;
    std::vector<Pose2> m_collisionPoses;
};

// A heading in degrees normalised to (-180, 180].
double normalizedHeading(double degrees);

} // namespace stereoavoid
