#include "core/sim/SimSource.h"

#include "core/calibration/CalibrationWriter.h"

#include <QDir>
#include <QStandardPaths>

#include <algorithm>
#include <filesystem>

namespace stereoavoid {

namespace {

std::string calibrationFolder(const std::string &given)
{
    if (!given.empty())
        return given;
    const QString cache = QStandardPaths::writableLocation(QStandardPaths::CacheLocation);
    return ((cache.isEmpty() ? QDir::tempPath() + QStringLiteral("/stereo-avoid") : cache)
            + QStringLiteral("/calibration"))
        .toStdString();
}

} // namespace

SimSource::SimSource(Course course, Options options)
    : m_renderer(std::move(course))
    , m_options(std::move(options))
    , m_robot(m_renderer.course())
{
}

SimSource::~SimSource()
{
    close();
}

std::expected<void, std::string> SimSource::openDevice()
{
    const Course &course = m_renderer.course();
    const std::filesystem::path folder(calibrationFolder(m_options.calibrationFolder));
    std::error_code error; // a folder that cannot be made shows as a failed write
    std::filesystem::create_directories(folder, error);
    const std::string file = (folder / ("sim-" + course.name + ".yaml")).string();
    if (auto written = writeCalibration(courseCalibration(course), file); !written)
        return std::unexpected(description() + ": cannot save the course's calibration: " + written.error());
    m_calibrationFile = file;
    {
        const std::lock_guard lock(m_mutex);
        m_closing = false;
        m_delivered = m_drivenFrame = m_discardDriveOf = -1;
    }
    // A course may give any positive rate: a period beyond a day is as good as none coming.
    const double periodUs = std::min(1e6 / course.robot.rateHz, 86400e6);
    m_clock.setPeriod(m_options.paced ? std::chrono::microseconds(static_cast<long long>(periodUs))
                                      : std::chrono::microseconds(0));
    m_clock.restart();
    reportStatus(SourceState::Streaming);
    return {};
}

std::string SimSource::endMessage() const
{
    const std::string collisions = std::to_string(m_robot.collisions()) + " collision(s)";
    if (m_robot.reachedGoal())
        return description() + ": reached the goal in " + QString::number(m_robot.timeS(), 'f', 1).toStdString()
            + " s with " + collisions;
    return description() + ": time limit of " + QString::number(m_renderer.course().timeLimitS).toStdString()
        + " s reached with " + collisions;
}

std::expected<CapturedPair, GrabError> SimSource::grabFrame(std::chrono::milliseconds timeout)
{
    Pose2 pose;
    int collisions = 0;
    long long frame = 0;
    {
        std::unique_lock lock(m_mutex);
        const auto wait = std::min(timeout, std::chrono::milliseconds(kDriveWaitMs));
        if (!m_driven.wait_for(lock, wait, [&] { return m_closing || m_drivenFrame == m_delivered; }))
            return std::unexpected(GrabError{GrabError::Kind::Timeout, description() + ": waiting for the suggestion"});
        if (m_closing)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": closed"});
        if (m_robot.finished() && !m_options.paced)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, endMessage()});
    }
    if (!m_clock.waitForNextFrame())
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, description() + ": closed"});
    {
        const std::lock_guard lock(m_mutex);
        pose = m_robot.pose();
        collisions = m_robot.collisions();
        frame = ++m_delivered;
    }
    RenderedFrame rendered = m_renderer.render(pose);
    auto truth = std::make_shared<FrameTruth>();
    truth->disparity = rendered.disparity;
    truth->x = pose.x;
    truth->y = pose.y;
    truth->headingDeg = pose.headingDeg;
    truth->collisions = collisions;
    CapturedPair pair;
    pair.left = rendered.left;
    pair.right = rendered.right;
    pair.origin = description() + "#" + std::to_string(frame);
    pair.truth = std::move(truth);
    return pair;
}

void SimSource::closeDevice()
{
    m_clock.cancel();
    const std::lock_guard lock(m_mutex);
    m_closing = true;
    m_driven.notify_all();
}

void SimSource::drive(const DriveCommand &command)
{
    const std::lock_guard lock(m_mutex);
    if (command.sequence != m_delivered || m_drivenFrame == m_delivered)
        return; // a re-decision, or a frame of an earlier opening
    m_drivenFrame = command.sequence;
    m_driven.notify_all();
    if (command.sequence == m_discardDriveOf)
        return;
    m_stabilizer.setOptions(command.hold);
    // Simulated time, tick after tick, so that --hold-ms means the same in every run.
    const auto nowMs = static_cast<std::int64_t>(m_robot.timeS() * 1000.0 + 0.5);
    const Direction held = m_stabilizer.update(command.operatorStop ? Direction::Stop : command.suggestion, nowMs);
    const Direction acting = command.operatorStop ? Direction::Stop : held;
    if (m_robot.finished())
        return;
    m_robot.step(acting);
    m_acting = acting;
}

void SimSource::resetRobot()
{
    const std::lock_guard lock(m_mutex);
    m_robot.reset();
    m_stabilizer.reset();
    m_acting.reset();
    if (m_drivenFrame != m_delivered)
        m_discardDriveOf = m_delivered; // rendered at the old pose
}

SimRunResults SimSource::resultsLocked() const
{
    SimRunResults r;
    r.reached = m_robot.reachedGoal();
    r.timeS = m_robot.timeS();
    r.pathM = m_robot.pathM();
    r.collisions = m_robot.collisions();
    r.turns = m_robot.turnTicks();
    r.rotations = m_robot.rotationsBegun();
    r.stops = m_robot.stopTicks();
    r.flipsPerMinute = m_robot.flipsPerMinute();
    return r;
}

SimRunResults SimSource::results() const
{
    const std::lock_guard lock(m_mutex);
    return resultsLocked();
}

SimSnapshot SimSource::snapshot() const
{
    const std::lock_guard lock(m_mutex);
    SimSnapshot s;
    s.pose = m_robot.pose();
    s.path = m_robot.path();
    s.collisionPoses = m_robot.collisionPoses();
    s.results = resultsLocked();
    s.finished = m_robot.finished();
    s.acting = m_acting;
    return s;
}

} // namespace stereoavoid
