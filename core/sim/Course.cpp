#include "core/sim/Course.h"

#include "core/base/EnumNames.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>

#include <Eigen/Core>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>

namespace stereoavoid {

namespace {

constexpr EnumNameTable<CourseObject::Type, 3> kTypes{{
    {CourseObject::Type::Box, "box"},
    {CourseObject::Type::Cylinder, "cylinder"},
    {CourseObject::Type::Wall, "wall"},
}};

constexpr EnumNameTable<SurfaceTexture, 3> kTextures{{
    {SurfaceTexture::Noise, "noise"},
    {SurfaceTexture::Checker, "checker"},
    {SurfaceTexture::Plain, "plain"},
}};

// A course is a few kilobytes; a file far larger is not one and is not read into memory.
constexpr qint64 kMaxCourseBytes = 4 << 20;
constexpr int kMinImageSide = 16;
constexpr int kMaxImageSide = 8192;

template <typename Enum, std::size_t N>
std::string allowedNames(const EnumNameTable<Enum, N> &names)
{
    std::string text;
    for (const auto &entry : names) {
        if (!text.empty())
            text += ", ";
        text += entry.second;
    }
    return text;
}

// The shortest text that reads back as the same double: "-0.3", not "-0.300000".
std::string numberText(double value)
{
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    return std::string(text, result.ptr);
}

// A JSON value as the message shows what was found.
std::string valueText(const QJsonValue &value)
{
    switch (value.type()) {
    case QJsonValue::Null: return "null";
    case QJsonValue::Bool: return value.toBool() ? "true" : "false";
    case QJsonValue::Double: return numberText(value.toDouble());
    case QJsonValue::String: return "\"" + value.toString().toStdString() + "\"";
    case QJsonValue::Array: return "an array";
    case QJsonValue::Object: return "an object";
    case QJsonValue::Undefined: break;
    }
    return "nothing";
}

// Reads one course, keeping the first error only: every message is one line naming the source and
// the field. After an error the values read are meaningless; parse() returns the error instead.
class CourseParser
{
public:
    explicit CourseParser(std::string source)
        : m_source(std::move(source))
    {
    }

    std::expected<Course, std::string> parse(const QJsonObject &root);

private:
    bool failed() const { return !m_error.empty(); }

    void fail(const std::string &field, const std::string &message)
    {
        if (!failed())
            m_error = m_source + ": " + field + ": " + message;
    }

    static std::string join(const std::string &path, const char *key)
    {
        return path.empty() ? std::string(key) : path + "." + key;
    }

    // Refuses keys the format does not know; a misspelt optional field would go unnoticed.
    void onlyKnownKeys(const QJsonObject &object, const std::string &path, std::initializer_list<const char *> known,
                       const std::string &what = {})
    {
        for (auto it = object.begin(); it != object.end(); ++it) {
            const std::string key = it.key().toStdString();
            if (std::ranges::find(known, key, [](const char *k) { return std::string_view(k); }) != known.end())
                continue;
            std::string allowed;
            for (const char *k : known)
                allowed += (allowed.empty() ? "" : ", ") + std::string(k);
            fail(join(path, key.c_str()), "unknown field" + (what.empty() ? std::string() : " for a " + what)
                                              + "; allowed: " + allowed);
            return;
        }
    }

    QJsonObject object(const QJsonObject &parent, const char *key, const std::string &path)
    {
        const std::string field = join(path, key);
        const QJsonValue value = parent.value(QLatin1String(key));
        if (value.isUndefined()) {
            fail(field, "missing");
            return {};
        }
        if (!value.isObject()) {
            fail(field, "must be an object (got " + valueText(value) + ")");
            return {};
        }
        return value.toObject();
    }

    double number(const QJsonObject &parent, const char *key, const std::string &path,
                  std::optional<double> fallback = std::nullopt)
    {
        const std::string field = join(path, key);
        const QJsonValue value = parent.value(QLatin1String(key));
        if (value.isUndefined()) {
            if (fallback)
                return *fallback;
            fail(field, "missing");
            return 0.0;
        }
        if (!value.isDouble()) {
            fail(field, "must be a number (got " + valueText(value) + ")");
            return 0.0;
        }
        return value.toDouble();
    }

    double positive(const QJsonObject &parent, const char *key, const std::string &path,
                    std::optional<double> fallback = std::nullopt)
    {
        const double v = number(parent, key, path, fallback);
        if (!failed() && !(v > 0.0))
            fail(join(path, key), "must be > 0 (got " + numberText(v) + ")");
        return v;
    }

    // A whole number in [low, high]; JSON has only doubles, so 640 and 640.0 are both fine.
    double whole(const QJsonObject &parent, const char *key, const std::string &path, double low, double high,
                 std::optional<double> fallback = std::nullopt)
    {
        const double v = number(parent, key, path, fallback);
        if (!failed() && (v != std::floor(v) || v < low || v > high))
            fail(join(path, key), "must be a whole number from " + numberText(low) + " to " + numberText(high)
                                      + " (got " + numberText(v) + ")");
        return v;
    }

    SurfaceTexture texture(const QJsonObject &parent, const std::string &path)
    {
        const std::string field = join(path, "texture");
        const QJsonValue value = parent.value(QLatin1String("texture"));
        if (value.isUndefined())
            return SurfaceTexture::Noise;
        if (!value.isString()) {
            fail(field, "must be a string (got " + valueText(value) + "); allowed: " + allowedNames(kTextures));
            return SurfaceTexture::Noise;
        }
        const std::string name = value.toString().toStdString();
        if (const auto t = surfaceTextureFromString(name))
            return *t;
        fail(field, "unknown texture '" + name + "'; allowed: " + allowedNames(kTextures));
        return SurfaceTexture::Noise;
    }

    SimCamera camera(const QJsonObject &root);
    RobotSpec robot(const QJsonObject &root);
    Pose2 start(const QJsonObject &root);
    Goal goal(const QJsonObject &root);
    std::vector<CourseObject> objects(const QJsonObject &root);
    CourseObject courseObject(const QJsonValue &value, const std::string &path);

    std::string m_source;
    std::string m_error;
};

SimCamera CourseParser::camera(const QJsonObject &root)
{
    const std::string path = "camera";
    const QJsonObject o = object(root, "camera", "");
    SimCamera c;
    if (failed())
        return c;
    onlyKnownKeys(o, path, {"width", "height", "focal_px", "baseline_m", "height_m", "pitch_deg"});
    c.width = static_cast<int>(whole(o, "width", path, kMinImageSide, kMaxImageSide));
    c.height = static_cast<int>(whole(o, "height", path, kMinImageSide, kMaxImageSide));
    c.focalPx = positive(o, "focal_px", path);
    c.baselineM = positive(o, "baseline_m", path);
    c.heightM = positive(o, "height_m", path);
    c.pitchDeg = number(o, "pitch_deg", path, 0.0);
    if (!failed() && !(c.pitchDeg > -90.0 && c.pitchDeg < 90.0))
        fail("camera.pitch_deg", "must be > -90 and < 90 (got " + numberText(c.pitchDeg) + ")");
    return c;
}

RobotSpec CourseParser::robot(const QJsonObject &root)
{
    const std::string path = "robot";
    const QJsonObject o = object(root, "robot", "");
    RobotSpec r;
    if (failed())
        return r;
    onlyKnownKeys(o, path, {"radius_m", "speed_mps", "turn_dps", "rate_hz"});
    r.radiusM = positive(o, "radius_m", path);
    r.speedMps = positive(o, "speed_mps", path);
    r.turnDps = positive(o, "turn_dps", path);
    r.rateHz = positive(o, "rate_hz", path);
    return r;
}

Pose2 CourseParser::start(const QJsonObject &root)
{
    const std::string path = "start";
    const QJsonObject o = object(root, "start", "");
    Pose2 p;
    if (failed())
        return p;
    onlyKnownKeys(o, path, {"x", "y", "heading_deg"});
    p.x = number(o, "x", path);
    p.y = number(o, "y", path);
    p.headingDeg = number(o, "heading_deg", path);
    return p;
}

Goal CourseParser::goal(const QJsonObject &root)
{
    const std::string path = "goal";
    const QJsonObject o = object(root, "goal", "");
    Goal g;
    if (failed())
        return g;
    onlyKnownKeys(o, path, {"x", "y", "radius_m"});
    g.x = number(o, "x", path);
    g.y = number(o, "y", path);
    g.radiusM = positive(o, "radius_m", path);
    return g;
}

CourseObject CourseParser::courseObject(const QJsonValue &value, const std::string &path)
{
    CourseObject c;
    if (!value.isObject()) {
        fail(path, "must be an object (got " + valueText(value) + ")");
        return c;
    }
    const QJsonObject o = value.toObject();
    const QJsonValue type = o.value(QLatin1String("type"));
    if (type.isUndefined()) {
        fail(path + ".type", "missing; allowed: " + allowedNames(kTypes));
        return c;
    }
    if (!type.isString()) {
        fail(path + ".type", "must be a string (got " + valueText(type) + "); allowed: " + allowedNames(kTypes));
        return c;
    }
    const std::string typeName = type.toString().toStdString();
    const auto t = objectTypeFromString(typeName);
    if (!t) {
        fail(path + ".type", "unknown type '" + typeName + "'; allowed: " + allowedNames(kTypes));
        return c;
    }
    c.type = *t;
    switch (c.type) {
    case CourseObject::Type::Box:
        onlyKnownKeys(o, path, {"type", "x", "y", "width", "depth", "height", "yaw_deg", "texture"}, "box");
        c.x = number(o, "x", path);
        c.y = number(o, "y", path);
        c.width = positive(o, "width", path);
        c.depth = positive(o, "depth", path);
        c.height = positive(o, "height", path);
        c.yawDeg = number(o, "yaw_deg", path, 0.0);
        break;
    case CourseObject::Type::Cylinder:
        onlyKnownKeys(o, path, {"type", "x", "y", "radius", "height", "texture"}, "cylinder");
        c.x = number(o, "x", path);
        c.y = number(o, "y", path);
        c.radius = positive(o, "radius", path);
        c.height = positive(o, "height", path);
        break;
    case CourseObject::Type::Wall:
        onlyKnownKeys(o, path, {"type", "x1", "y1", "x2", "y2", "height", "texture"}, "wall");
        c.x1 = number(o, "x1", path);
        c.y1 = number(o, "y1", path);
        c.x2 = number(o, "x2", path);
        c.y2 = number(o, "y2", path);
        c.height = positive(o, "height", path);
        if (!failed() && c.x1 == c.x2 && c.y1 == c.y2)
            fail(path, "a wall's two ends must differ (both are (" + numberText(c.x1) + ", " + numberText(c.y1) + "))");
        break;
    }
    c.texture = texture(o, path);
    return c;
}

std::vector<CourseObject> CourseParser::objects(const QJsonObject &root)
{
    std::vector<CourseObject> list;
    const QJsonValue value = root.value(QLatin1String("objects"));
    if (value.isUndefined()) {
        fail("objects", "missing (an array; it may be empty)");
        return list;
    }
    if (!value.isArray()) {
        fail("objects", "must be an array (got " + valueText(value) + ")");
        return list;
    }
    const QJsonArray array = value.toArray();
    list.reserve(static_cast<std::size_t>(array.size()));
    for (qsizetype i = 0; i < array.size() && !failed(); ++i)
        list.push_back(courseObject(array.at(i), "objects[" + std::to_string(i) + "]"));
    return list;
}

std::expected<Course, std::string> CourseParser::parse(const QJsonObject &root)
{
    Course course;
    course.source = m_source;
    onlyKnownKeys(root, "", {"name", "description", "camera", "robot", "start", "goal", "time_limit_s", "seed",
                             "floor", "objects"});

    const QJsonValue name = root.value(QLatin1String("name"));
    if (name.isUndefined())
        fail("name", "missing");
    else if (!name.isString())
        fail("name", "must be a string (got " + valueText(name) + ")");
    else if (name.toString().trimmed().isEmpty())
        fail("name", "must not be empty");
    course.name = name.toString().toStdString();
    if (const QJsonValue d = root.value(QLatin1String("description")); !d.isUndefined() && !d.isString())
        fail("description", "must be a string (got " + valueText(d) + ")");

    course.camera = camera(root);
    course.robot = robot(root);
    course.start = start(root);
    course.goal = goal(root);
    course.timeLimitS = positive(root, "time_limit_s", "", 120.0);
    course.seed = static_cast<std::uint32_t>(whole(root, "seed", "", 0.0, 4294967295.0, 1.0));

    if (const QJsonValue floor = root.value(QLatin1String("floor")); !floor.isUndefined()) {
        const QJsonObject f = object(root, "floor", "");
        if (!failed()) {
            onlyKnownKeys(f, "floor", {"texture"});
            course.floorTexture = texture(f, "floor");
        }
    }
    course.objects = objects(root);
    if (failed())
        return std::unexpected(m_error);

    if (const auto hit = overlappingObject(course, course.start.x, course.start.y, course.robot.radiusM)) {
        fail("start", "the robot's disc (radius " + numberText(course.robot.radiusM) + " m) overlaps objects["
                          + std::to_string(*hit) + "] (" + std::string(toString(course.objects[*hit].type)) + ")");
        return std::unexpected(m_error);
    }
    return course;
}

// Distance from p to the segment a-b.
double pointSegmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    const Eigen::Vector2d e = b - a;
    const double length2 = e.squaredNorm();
    const double s = length2 > 0.0 ? std::clamp((p - a).dot(e) / length2, 0.0, 1.0) : 0.0;
    return (p - (a + s * e)).norm();
}

double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return a.x() * b.y() - a.y() * b.x();
}

bool segmentsIntersect(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                       const Eigen::Vector2d &d)
{
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    // Proper crossings only; touching and collinear cases give distance 0 through the endpoint
    // distances anyway.
    return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}

double segmentSegmentDistance(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                              const Eigen::Vector2d &d)
{
    if (segmentsIntersect(a, b, c, d))
        return 0.0;
    return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d), pointSegmentDistance(c, a, b),
                     pointSegmentDistance(d, a, b)});
}

// A box's footprint in its own frame: the point's coordinates along the box's x (depth) and y
// (width) axes, measured from its centre.
Eigen::Vector2d boxLocal(const CourseObject &box, double x, double y)
{
    const double yaw = box.yawDeg * (std::numbers::pi / 180.0);
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = x - box.x, dy = y - box.y;
    return {c * dx + s * dy, -s * dx + c * dy};
}

// Whether the segment a-b meets the rectangle [-half, half] (Liang-Barsky clipping).
bool segmentMeetsRectangle(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &half)
{
    double t0 = 0.0, t1 = 1.0;
    const Eigen::Vector2d d = b - a;
    for (int axis = 0; axis < 2; ++axis) {
        if (d(axis) == 0.0) {
            if (std::abs(a(axis)) > half(axis))
                return false;
            continue;
        }
        double ta = (-half(axis) - a(axis)) / d(axis), tb = (half(axis) - a(axis)) / d(axis);
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1)
            return false;
    }
    return true;
}

} // namespace

std::string_view toString(CourseObject::Type type) { return nameOfEnum(kTypes, type); }
std::optional<CourseObject::Type> objectTypeFromString(std::string_view text) { return enumFromName(kTypes, text); }
std::string_view toString(SurfaceTexture texture) { return nameOfEnum(kTextures, texture); }
std::optional<SurfaceTexture> surfaceTextureFromString(std::string_view text) { return enumFromName(kTextures, text); }

std::expected<Course, std::string> parseCourse(const QByteArray &json, const std::string &sourceName)
{
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(json, &error);
    if (error.error != QJsonParseError::NoError)
        return std::unexpected(sourceName + ": not JSON: " + error.errorString().toStdString() + " at offset "
                               + std::to_string(error.offset));
    if (!document.isObject())
        return std::unexpected(sourceName + ": not a course: expected a JSON object");
    return CourseParser(sourceName).parse(document.object());
}

std::expected<Course, std::string> readCourseFile(const std::string &path)
{
    const QString name = QString::fromStdString(path);
    const QFileInfo info(name);
    if (!info.exists())
        return std::unexpected(path + ": no such file");
    if (info.isDir())
        return std::unexpected(path + ": is a folder, not a course file");
    if (info.size() > kMaxCourseBytes)
        return std::unexpected(path + ": too large to be a course (" + std::to_string(info.size()) + " bytes)");
    QFile file(name);
    if (!file.open(QIODevice::ReadOnly))
        return std::unexpected(path + ": cannot be read: " + file.errorString().toStdString());
    return parseCourse(file.readAll(), path);
}

double footprintDistance(const CourseObject &object, double x, double y)
{
    const Eigen::Vector2d p(x, y);
    switch (object.type) {
    case CourseObject::Type::Box: {
        const Eigen::Vector2d half(object.depth / 2.0, object.width / 2.0);
        return (boxLocal(object, x, y).cwiseAbs() - half).cwiseMax(0.0).norm();
    }
    case CourseObject::Type::Cylinder:
        return std::max(0.0, (p - Eigen::Vector2d(object.x, object.y)).norm() - object.radius);
    case CourseObject::Type::Wall:
        return pointSegmentDistance(p, {object.x1, object.y1}, {object.x2, object.y2});
    }
    return std::numeric_limits<double>::infinity();
}

double footprintDistance(const CourseObject &object, double x0, double y0, double x1, double y1)
{
    const Eigen::Vector2d a(x0, y0), b(x1, y1);
    switch (object.type) {
    case CourseObject::Type::Box: {
        const Eigen::Vector2d half(object.depth / 2.0, object.width / 2.0);
        const Eigen::Vector2d la = boxLocal(object, x0, y0), lb = boxLocal(object, x1, y1);
        if (segmentMeetsRectangle(la, lb, half))
            return 0.0;
        // Apart, the nearest points are an end of the segment or a corner of the rectangle.
        double d = std::min((la.cwiseAbs() - half).cwiseMax(0.0).norm(), (lb.cwiseAbs() - half).cwiseMax(0.0).norm());
        for (const double sx : {-1.0, 1.0})
            for (const double sy : {-1.0, 1.0})
                d = std::min(d, pointSegmentDistance({sx * half.x(), sy * half.y()}, la, lb));
        return d;
    }
    case CourseObject::Type::Cylinder:
        return std::max(0.0, pointSegmentDistance({object.x, object.y}, a, b) - object.radius);
    case CourseObject::Type::Wall:
        return segmentSegmentDistance(a, b, {object.x1, object.y1}, {object.x2, object.y2});
    }
    return std::numeric_limits<double>::infinity();
}

std::optional<std::size_t> overlappingObject(const Course &course, double x, double y, double radius)
{
    for (std::size_t i = 0; i < course.objects.size(); ++i) {
        if (footprintDistance(course.objects[i], x, y) < radius)
            return i;
    }
    return std::nullopt;
}

std::optional<std::size_t> overlappingObjectAlong(const Course &course, double x0, double y0, double x1, double y1,
                                                  double radius)
{
    for (std::size_t i = 0; i < course.objects.size(); ++i) {
        if (footprintDistance(course.objects[i], x0, y0, x1, y1) < radius)
            return i;
    }
    return std::nullopt;
}

} // namespace stereoavoid
