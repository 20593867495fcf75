#pragma once

#include "core/decision/GroundParameters.h"

#include <QByteArray>

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stereoavoid {

// A simulated course (SPEC 4c): the camera, the robot, where it starts, where it must go and the
// objects in its way. World frame: x forward at the start, y to the left, z up, metres; headings
// in degrees, counter-clockwise, 0 = +x.
//
// The course file. Required: "name" (a non-empty string), "camera" {width, height, focal_px,
// baseline_m, height_m}, "robot" {radius_m, speed_mps, turn_dps, rate_hz}, "start" {x, y,
// heading_deg}, "goal" {x, y, radius_m} and "objects" (an array, which may be empty), each object
// with "type" and its shape: box {x, y, width, depth, height}, cylinder {x, y, radius, height},
// wall {x1, y1, x2, y2, height}. Optional, with their defaults: camera.pitch_deg 0 (down is
// positive, -90 < pitch < 90), "time_limit_s" 120, "seed" 1 (0 .. 2^32 - 1), "floor" {"texture":
// "noise"}, an object's "texture" "noise" and a box's "yaw_deg" 0; "description" (a string) is
// allowed and ignored. Camera width and height are whole numbers from 16 to 8192; every size,
// radius, height, focal length, baseline, speed, turn rate, rate and the time limit is > 0; a
// wall's ends are distinct. A field the format does not know is refused (a misspelt optional
// field would otherwise silently take its default), and so is a start whose disc overlaps an
// object.
struct SimCamera {
    int width = 640;
    int height = 480;
    double focalPx = 500;
    double baselineM = 0.12;
    double heightM = 0.40;
    double pitchDeg = 0; // down is positive
};

// The camera's mount above the floor (SPEC 4b), as the ground step takes it.
inline CameraMount mountOf(const SimCamera &camera) { return {camera.heightM, camera.pitchDeg}; }

struct RobotSpec {
    double radiusM = 0.25;
    double speedMps = 0.30;
    double turnDps = 45;
    double rateHz = 10; // decision ticks per second
};

struct Pose2 {
    double x = 0;
    double y = 0;
    double headingDeg = 0; // counter-clockwise, 0 = +x
};

struct Goal {
    double x = 0;
    double y = 0;
    double radiusM = 0.5;
};

// noise: seeded random grey a block matcher can match; checker: 10 cm squares; plain: one grey,
// textureless (the case a stereo matcher cannot see).
enum class SurfaceTexture { Noise, Checker, Plain };

struct CourseObject {
    // Box: x, y its centre, depth along its own x axis and width along its y axis, turned by
    // yawDeg; cylinder: x, y, radius; wall: a vertical rectangle of zero thickness over the
    // segment (x1, y1)-(x2, y2). Each stands on the floor and is `height` tall.
    enum class Type { Box, Cylinder, Wall };
    Type type = Type::Box;
    double x = 0, y = 0, width = 0, depth = 0, height = 0, yawDeg = 0, radius = 0, x1 = 0, y1 = 0, x2 = 0, y2 = 0;
    SurfaceTexture texture = SurfaceTexture::Noise;
};

struct Course {
    std::string name;
    SimCamera camera;
    RobotSpec robot;
    Pose2 start;
    Goal goal;
    double timeLimitS = 120;
    std::uint32_t seed = 1;
    SurfaceTexture floorTexture = SurfaceTexture::Noise;
    std::vector<CourseObject> objects;
    std::string source; // file name or "sim:NAME", for messages
};

// The names used in course files: "box", "cylinder", "wall"; "noise", "checker", "plain".
std::string_view toString(CourseObject::Type type);
std::optional<CourseObject::Type> objectTypeFromString(std::string_view text);
std::string_view toString(SurfaceTexture texture);
std::optional<SurfaceTexture> surfaceTextureFromString(std::string_view text);

// The course in `json`; an error is one line naming `sourceName` and the field, such as
// "x.json: objects[2].width: must be > 0 (got -0.3)". The course's `source` is `sourceName`.
std::expected<Course, std::string> parseCourse(const QByteArray &json, const std::string &sourceName);
// Reads and parses a course file; errors name `path` as given.
std::expected<Course, std::string> readCourseFile(const std::string &path);

// Distance (m) from the point (x, y) to the object's footprint on the floor: 0 inside it. Box: the
// turned rectangle; cylinder: the disc; wall: the segment.
double footprintDistance(const CourseObject &object, double x, double y);
// Distance (m) from the segment (x0, y0)-(x1, y1) to the object's footprint: 0 when they meet.
// The disc swept along a translation overlaps the object when this is below its radius.
double footprintDistance(const CourseObject &object, double x0, double y0, double x1, double y1);

// The first object (index into course.objects) that a disc of `radius` centred at (x, y)
// overlaps: footprint distance below the radius. Touching (distance == radius) is not overlapping.
std::optional<std::size_t> overlappingObject(const Course &course, double x, double y, double radius);
// The same for the disc swept from (x0, y0) to (x1, y1), so that a long step cannot jump over a
// thin object.
std::optional<std::size_t> overlappingObjectAlong(const Course &course, double x0, double y0, double x1, double y1,
                                                  double radius);

} // namespace stereoavoid
