#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/PacedClock.h"
#include "core/capture/RobotDrive.h"
#include "core/decision/SuggestionStabilizer.h"
#include "core/sim/CourseRenderer.h"
#include "core/sim/SimRobot.h"

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace stereoavoid {

// A run's results, with the column names of SPEC 4c.
struct SimRunResults {
    bool reached = false;
    double timeS = 0.0;
    double pathM = 0.0;
    int collisions = 0;
    int turns = 0;
    int rotations = 0;
    int stops = 0;
    double flipsPerMinute = 0.0;
};

// The robot as it is now, for the window's top-down view.
struct SimSnapshot {
    Pose2 pose;
    std::vector<Pose2> path;
    std::vector<Pose2> collisionPoses;
    SimRunResults results;
    bool finished = false;
    std::optional<Direction> acting; // what moved the robot on the last tick
};

// A simulated course as a frame source (SPEC 4c), closed loop: each frame is rendered at the
// robot's pose, and the next one only after the suggestion decided on it has moved the robot
// (RobotDrive), so frames and ticks go in lockstep. The hysteresis runs in simulated time (tick
// after tick at rate_hz). The course's camera is an ideal rectified pair, saved as a calibration
// file so that distances (T in metres) work.
//
// Paced (`--fps` not 0: the window), frames come at rate_hz and a robot that reached the goal or
// ran out of time stays there, still rendered, until resetRobot(). Unpaced (headless runs and
// evaluations), frames come as fast as they are decided on and the stream ends at the goal or the
// time limit. The sequence numbers of FrameSource are counted here too: both start at 0 on open.
class SimSource : public FrameSource, private RobotDrive
{
public:
    struct Options {
        bool paced = true;
        std::string calibrationFolder; // where the course's calibration is saved; empty: the cache
    };

    SimSource(Course course, Options options);
    ~SimSource() override;

    std::string description() const override { return "sim:" + m_renderer.course().name; }
    std::string calibrationFile() const override { return m_calibrationFile; }
    RobotDrive *robotDrive() override { return this; }
    std::optional<CameraMount> cameraMount() const override
    {
        return mountOf(course().camera);
    }

    const Course &course() const { return m_renderer.course(); }
    SimSnapshot snapshot() const;
    SimRunResults results() const;
    // Waited for the frame's suggestion longer than this: a Timeout grab, and the wait goes on.
    static constexpr int kDriveWaitMs = 200;

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    void drive(const DriveCommand &command) override;
    void resetRobot() override;
    SimRunResults resultsLocked() const;
    std::string endMessage() const;

    CourseRenderer m_renderer;
    Options m_options;
    std::string m_calibrationFile;
    PacedClock m_clock;

    mutable std::mutex m_mutex;
    std::condition_variable m_driven;
    SimRobot m_robot;
    SuggestionStabilizer m_stabilizer;
    std::optional<Direction> m_acting;
    long long m_delivered = -1;       // the last frame handed out
    long long m_drivenFrame = -1;     // the last frame whose suggestion was applied
    long long m_discardDriveOf = -1;  // rendered before a reset: its suggestion must not move the new run
    bool m_closing = false;
};

} // namespace stereoavoid
