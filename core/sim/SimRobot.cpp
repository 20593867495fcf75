#include "core/sim/SimRobot.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stereoavoid {

namespace {

// A rotation's remainder below this is rounding, not another tick's worth of turning.
constexpr double kAngleEpsilon = 1e-9;

} // namespace

double normalizedHeading(double degrees)
{
    double h = std::fmod(degrees, 360.0);
    if (h <= -180.0)
        h += 360.0;
    else if (h > 180.0)
        h -= 360.0;
    return h;
}

SimRobot::SimRobot(const Course &course)
    : m_course(course)
{
    // The first tick whose time reaches the limit ends the run (a limit between two ticks rounds up).
    const double ticks = std::ceil(m_course.timeLimitS * m_course.robot.rateHz - kAngleEpsilon);
    m_tickLimit = static_cast<int>(std::clamp(ticks, 1.0, 2e9));
    reset();
}

void SimRobot::reset()
{
    m_pose = m_course.start;
    m_pose.headingDeg = normalizedHeading(m_pose.headingDeg);
    m_rotationStartDeg = 0;
    m_rotationDoneDeg = kHalfTurnDeg;
    m_collisionArmed = true;
    m_reachedGoal = false;
    m_ticks = 0;
    m_collisions = 0;
    m_pathM = 0;
    m_turnTicks = 0;
    m_rotationsBegun = 0;
    m_stopTicks = 0;
    m_flips = 0;
    m_hasLast = false;
    m_last = Direction::Stop;
    m_path.assign(1, m_pose);
    m_collisionPoses.clear();
    updateGoal();
}

double SimRobot::timeS() const
{
    return m_ticks / m_course.robot.rateHz;
}

double SimRobot::flipsPerMinute() const
{
    const double t = timeS();
    return t > 0.0 ? m_flips / (t / 60.0) : 0.0;
}

void SimRobot::turn(double degrees)
{
    m_pose.headingDeg = normalizedHeading(m_pose.headingDeg + degrees);
}

void SimRobot::translate(double distance)
{
    const double heading = m_pose.headingDeg * (std::numbers::pi / 180.0);
    const double x = m_pose.x + distance * std::cos(heading);
    const double y = m_pose.y + distance * std::sin(heading);
    // The disc swept along the step, so that a long step cannot pass through a thin object.
    if (overlappingObjectAlong(m_course, m_pose.x, m_pose.y, x, y, m_course.robot.radiusM)) {
        if (m_collisionArmed) {
            ++m_collisions;
            m_collisionPoses.push_back(m_pose);
            m_collisionArmed = false;
        }
        return;
    }
    m_pose.x = x;
    m_pose.y = y;
    m_pathM += std::abs(distance);
    m_collisionArmed = true;
}

void SimRobot::updateGoal()
{
    const double dx = m_pose.x - m_course.goal.x, dy = m_pose.y - m_course.goal.y;
    if (std::sqrt(dx * dx + dy * dy) <= m_course.goal.radiusM)
        m_reachedGoal = true;
}

void SimRobot::step(Direction acting)
{
    if (finished())
        return;

    // The counters follow the suggestion, whatever the robot does with it (see the header).
    if (m_hasLast && acting != m_last)
        ++m_flips;
    m_last = acting;
    m_hasLast = true;
    if (acting == Direction::Left || acting == Direction::Right)
        ++m_turnTicks;
    else if (acting == Direction::Stop)
        ++m_stopTicks;

    const RobotSpec &robot = m_course.robot;
    const double turnStep = robot.turnDps / robot.rateHz;
    if (!rotating() && acting == Direction::Rotate) {
        ++m_rotationsBegun;
        m_rotationStartDeg = m_pose.headingDeg;
        m_rotationDoneDeg = 0.0;
    }
    if (rotating()) {
        // Measured from where the rotation began, so that 180 degrees are exactly 180.
        m_rotationDoneDeg = std::min(kHalfTurnDeg, m_rotationDoneDeg + turnStep);
        if (kHalfTurnDeg - m_rotationDoneDeg < kAngleEpsilon)
            m_rotationDoneDeg = kHalfTurnDeg;
        m_pose.headingDeg = normalizedHeading(m_rotationStartDeg + m_rotationDoneDeg);
    } else {
        switch (acting) {
        case Direction::Forward:
            translate(robot.speedMps / robot.rateHz);
            break;
        case Direction::Left:
            turn(turnStep);
            translate(robot.speedMps / (2.0 * robot.rateHz));
            break;
        case Direction::Right:
            turn(-turnStep);
            translate(robot.speedMps / (2.0 * robot.rateHz));
            break;
        case Direction::Rotate: // handled above
        case Direction::Stop:
            break;
        }
    }

    ++m_ticks;
    m_path.push_back(m_pose);
    updateGoal();
}

} // namespace stereoavoid
