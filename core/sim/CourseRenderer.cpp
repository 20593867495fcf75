#include "core/sim/CourseRenderer.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <mutex>
#include <numbers>
#include <utility>
#include <vector>

namespace stereoavoid {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kDegree = std::numbers::pi / 180.0;

// ---- Hashing and noise: lattice values from integer hashing (no <random> distributions, whose
// output differs between standard libraries), so every machine draws the same texture.

std::uint64_t mix64(std::uint64_t z)
{
    // splitmix64's finaliser: every input bit moves every output bit.
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// One key per (seed, surface, octave); surfaces: the floor, each face of each object, the sky.
std::uint64_t surfaceKey(std::uint32_t seed, std::uint64_t surface, std::uint64_t octave)
{
    return mix64(mix64(seed) ^ (surface * 0x100000001B3ull + octave * 0xC2B2AE3D27D4EB4Full));
}

// floor() without a libm call (the build's baseline SSE2 has no rounding instruction).
std::int64_t floorToInt(double x)
{
    const auto i = static_cast<std::int64_t>(x);
    return i - (x < static_cast<double>(i) ? 1 : 0);
}

constexpr std::uint64_t kLatticeX = 0xD6E8FEB86659FD93ull;
constexpr std::uint64_t kLatticeY = 0xA0761D6478BD642Full;

// A lattice value in [-1, 1) from the surface key and the corner's coordinates, each already
// multiplied by its odd constant (so that a cell's four corners share those products).
double latticeValue(std::uint64_t key, std::uint64_t xTerm, std::uint64_t yTerm)
{
    std::uint64_t h = key ^ xTerm ^ yTerm;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
    h *= 0x94D049BB133111EBull;
    return static_cast<double>(static_cast<std::int64_t>(h)) * (1.0 / 9223372036854775808.0);
}

// The corner values of the last cell looked up, per octave: neighbouring pixels of a row mostly
// fall in the same cell (an octave is drawn only where a cell spans 1.5 pixels or more). A memo
// of a pure function: the greys do not depend on what it holds.
struct CellMemo {
    std::uint64_t key = 0;
    std::int64_t i = 0, j = 0;
    bool valid = false;
    double v00 = 0, v10 = 0, v01 = 0, v11 = 0;
};

// Value noise: the lattice values at the corners of (s, t)'s cell (cells of 1 / inverseCell),
// interpolated bilinearly.
double valueNoise(CellMemo &memo, std::uint64_t key, double s, double t, double inverseCell)
{
    const double x = s * inverseCell, y = t * inverseCell;
    const std::int64_t i = floorToInt(x), j = floorToInt(y);
    if (!memo.valid || memo.key != key || memo.i != i || memo.j != j) {
        const std::uint64_t x0 = static_cast<std::uint64_t>(i) * kLatticeX, x1 = x0 + kLatticeX;
        const std::uint64_t y0 = static_cast<std::uint64_t>(j) * kLatticeY, y1 = y0 + kLatticeY;
        memo = {key, i, j, true, latticeValue(key, x0, y0), latticeValue(key, x1, y0), latticeValue(key, x0, y1),
                latticeValue(key, x1, y1)};
    }
    const double ax = x - static_cast<double>(i), ay = y - static_cast<double>(j);
    const double top = memo.v00 + ax * (memo.v10 - memo.v00), bottom = memo.v01 + ax * (memo.v11 - memo.v01);
    return top + ay * (bottom - top);
}

// How much of a pattern survives when a pixel covers 1 / pixelsPerCell of its cell: all of it at
// 3 or more pixels per cell, nothing at 1.5 or fewer, where sampling would alias it into noise
// that differs between the views.
double survivingShare(double pixelsPerCell)
{
    return std::clamp(pixelsPerCell * (2.0 / 3.0) - 1.0, 0.0, 1.0);
}

struct Octave {
    double cellM;
    double amplitude; // grey levels
};
// Each octave four times coarser than the last: at f = 500 px the SAD matcher with its defaults
// matches a fronto-parallel noise wall everywhere from 0.3 m (d = 200) to 25 m (d = 2.4); two
// octaves (1.5 and 8 cm) would save only a tenth of the time.
constexpr std::array<Octave, 3> kNoiseOctaves{{{0.015, 55.0}, {0.06, 35.0}, {0.24, 25.0}}};
constexpr std::size_t kOctaves = kNoiseOctaves.size();
using SurfaceKeys = std::array<std::uint64_t, kOctaves>;
using NoiseMemo = std::array<CellMemo, kOctaves>;

SurfaceKeys surfaceKeys(std::uint32_t seed, std::uint64_t surface)
{
    SurfaceKeys keys{};
    for (std::size_t k = 0; k < kOctaves; ++k)
        keys[k] = surfaceKey(seed, surface, k);
    return keys;
}

constexpr double kNoiseMean = 128.0;
constexpr double kCheckerCellM = 0.10;
constexpr double kCheckerAmplitude = 65.0;
constexpr double kFloorPlainGrey = 120.0;
// Sky cells in pixels at the image centre: an angular size, as the sky is at infinity.
constexpr double kSkyFineCellPx = 4.0;
constexpr double kSkyCoarseCellPx = 16.0;
constexpr std::uint64_t kSkySurface = 0xFFFFFFFFull;

using OctaveShares = std::array<double, kOctaves>;

// How much of each noise octave survives where a pixel covers 1 / inverseFootprint metres along
// the baseline (0: the pixel covers everything, at a grazing angle).
OctaveShares octaveShares(double inverseFootprint)
{
    OctaveShares shares{};
    for (std::size_t k = 0; k < kOctaves; ++k)
        shares[k] = survivingShare(kNoiseOctaves[k].cellM * inverseFootprint);
    return shares;
}

// The grey of a surface at (s, t) (metres), with the octave shares of its footprint.
double surfaceGrey(NoiseMemo &memo, SurfaceTexture texture, const SurfaceKeys &keys, double s, double t,
                   double inverseFootprint, const OctaveShares &shares, double plainGrey)
{
    switch (texture) {
    case SurfaceTexture::Noise: {
        double g = kNoiseMean;
        for (std::size_t k = 0; k < kOctaves; ++k) {
            if (shares[k] > 0.0)
                g += shares[k] * kNoiseOctaves[k].amplitude
                    * valueNoise(memo[k], keys[k], s, t, 1.0 / kNoiseOctaves[k].cellM);
        }
        return g;
    }
    case SurfaceTexture::Checker: {
        const std::int64_t i = floorToInt(s * (1.0 / kCheckerCellM)), j = floorToInt(t * (1.0 / kCheckerCellM));
        const double sign = ((i + j) & 1) == 0 ? 1.0 : -1.0;
        return kNoiseMean + sign * kCheckerAmplitude * survivingShare(kCheckerCellM * inverseFootprint);
    }
    case SurfaceTexture::Plain:
        return plainGrey;
    }
    return kNoiseMean;
}

// ---- The scene.

enum Face { PlusX, MinusX, PlusY, MinusY, Top, Bottom, Side, FaceCount };

// An object prepared for ray casting.
struct Shape {
    CourseObject::Type type = CourseObject::Type::Box;
    SurfaceTexture texture = SurfaceTexture::Noise;
    int id = 0; // 1 + index
    double height = 0;
    Vector2d centre = Vector2d::Zero(); // box, cylinder
    double cosYaw = 1, sinYaw = 0;      // box
    Vector2d half = Vector2d::Zero();   // box: depth / 2, width / 2
    double radius = 0, inverseRadius = 0; // cylinder
    Vector2d a = Vector2d::Zero(), e = Vector2d::Zero(); // wall: first end, second end minus first
    double length = 0, inverseLength = 0;
    double plainGrey = kNoiseMean;
    std::array<SurfaceKeys, FaceCount> keys{}; // per face
};

Shape prepare(const CourseObject &object, std::size_t index, std::uint32_t seed)
{
    Shape s;
    s.type = object.type;
    s.texture = object.texture;
    s.id = static_cast<int>(index) + 1;
    s.height = object.height;
    s.centre = {object.x, object.y};
    s.cosYaw = std::cos(object.yawDeg * kDegree);
    s.sinYaw = std::sin(object.yawDeg * kDegree);
    s.half = {object.depth / 2.0, object.width / 2.0};
    s.radius = object.radius;
    s.inverseRadius = object.radius > 0 ? 1.0 / object.radius : 0.0;
    s.a = {object.x1, object.y1};
    s.e = Vector2d(object.x2, object.y2) - s.a;
    s.length = s.e.norm();
    s.inverseLength = s.length > 0 ? 1.0 / s.length : 0.0;
    // Plain surfaces differ a little from one another, so that two of them are told apart.
    s.plainGrey = 100.0 + static_cast<double>(mix64(mix64(seed) + index + 1) % 56);
    for (int face = 0; face < FaceCount; ++face)
        s.keys[static_cast<std::size_t>(face)] = surfaceKeys(seed, static_cast<std::uint64_t>(s.id) * FaceCount + static_cast<std::uint64_t>(face));
    return s;
}

// Rays are origin + t dir with dir's component along the optical axis 1, so t is the depth Z.
// Each test returns t, or infinity for no hit; `nearest` is the nearest hit so far, so that a
// farther one can be dropped early.
double intersectBox(const Shape &b, const Vector3d &o, const Vector3d &d, int &face)
{
    const double px = o.x() - b.centre.x(), py = o.y() - b.centre.y();
    const std::array<double, 3> p{b.cosYaw * px + b.sinYaw * py, -b.sinYaw * px + b.cosYaw * py, o.z()};
    const std::array<double, 3> v{b.cosYaw * d.x() + b.sinYaw * d.y(), -b.sinYaw * d.x() + b.cosYaw * d.y(), d.z()};
    const std::array<double, 3> lo{-b.half.x(), -b.half.y(), 0.0}, hi{b.half.x(), b.half.y(), b.height};
    const std::array<int, 3> loFace{MinusX, MinusY, Bottom}, hiFace{PlusX, PlusY, Top};
    double enter = -kInfinity, leave = kInfinity;
    int enterFace = -1;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        if (v[axis] == 0.0) {
            if (p[axis] < lo[axis] || p[axis] > hi[axis])
                return kInfinity;
            continue;
        }
        double t0 = (lo[axis] - p[axis]) / v[axis], t1 = (hi[axis] - p[axis]) / v[axis];
        int f0 = loFace[axis];
        if (t0 > t1) {
            std::swap(t0, t1);
            f0 = hiFace[axis];
        }
        if (t0 > enter) {
            enter = t0;
            enterFace = f0;
        }
        leave = std::min(leave, t1);
        if (enter > leave)
            return kInfinity;
    }
    if (enter <= 0.0 || enterFace == Bottom) // behind the camera, the camera inside it, or from below the floor
        return kInfinity;
    face = enterFace;
    return enter;
}

double intersectCylinder(const Shape &c, const Vector3d &o, const Vector3d &d, int &face)
{
    const double ox = o.x() - c.centre.x(), oy = o.y() - c.centre.y();
    const double a = d.x() * d.x() + d.y() * d.y();
    if (a > 0.0) {
        const double b = ox * d.x() + oy * d.y();
        const double disc = b * b - a * (ox * ox + oy * oy - c.radius * c.radius);
        if (disc >= 0.0) {
            const double t = (-b - std::sqrt(disc)) / a;
            const double z = o.z() + t * d.z();
            if (t > 0.0 && z >= 0.0 && z <= c.height) {
                face = Side;
                return t;
            }
        }
    }
    // The top, seen from above it.
    if (o.z() > c.height && d.z() < 0.0) {
        const double t = (c.height - o.z()) / d.z();
        const double x = ox + t * d.x(), y = oy + t * d.y();
        if (x * x + y * y <= c.radius * c.radius) {
            face = Top;
            return t;
        }
    }
    return kInfinity;
}

double cross2(double ax, double ay, double bx, double by)
{
    return ax * by - ay * bx;
}

double intersectWall(const Shape &w, const Vector3d &o, const Vector3d &d, double nearest)
{
    const double denominator = cross2(d.x(), d.y(), w.e.x(), w.e.y());
    if (denominator == 0.0) // seen edge on: zero thickness
        return kInfinity;
    const double inverse = 1.0 / denominator;
    const double qx = w.a.x() - o.x(), qy = w.a.y() - o.y();
    const double t = cross2(qx, qy, w.e.x(), w.e.y()) * inverse;
    if (t <= 0.0 || t >= nearest)
        return kInfinity;
    const double s = cross2(qx, qy, d.x(), d.y()) * inverse;
    if (s < 0.0 || s > 1.0)
        return kInfinity;
    const double z = o.z() + t * d.z();
    return z >= 0.0 && z <= w.height ? t : kInfinity;
}

double intersect(const Shape &shape, const Vector3d &o, const Vector3d &d, double nearest, int &face)
{
    switch (shape.type) {
    case CourseObject::Type::Box: return intersectBox(shape, o, d, face);
    case CourseObject::Type::Cylinder: return intersectCylinder(shape, o, d, face);
    case CourseObject::Type::Wall: face = Side; return intersectWall(shape, o, d, nearest);
    }
    return kInfinity;
}

// atan2(y, x) in (-pi, pi] within 1e-5 rad, by a polynomial: cheaper than libm's, and the same on
// every machine (libm's last bits are not). Only a texture coordinate rests on it.
double polarAngle(double y, double x)
{
    const double ax = std::abs(x), ay = std::abs(y);
    const double big = std::max(ax, ay);
    if (big == 0.0)
        return 0.0;
    const double a = std::min(ax, ay) / big, q = a * a;
    double r = a * (0.99997726 + q * (-0.33262347 + q * (0.19354346 + q * (-0.11643287 + q * (0.05265332 - q * 0.01172120)))));
    if (ay > ax)
        r = std::numbers::pi / 2 - r;
    if (x < 0.0)
        r = std::numbers::pi - r;
    return y < 0.0 ? -r : r;
}

// The surface at a hit: its outward normal (for a wall, either side's) and its texture
// coordinates in metres.
struct Surface {
    Vector3d normal;
    double s = 0, t = 0;
    bool twoSided = false;
};

Surface surfaceAt(const Shape &shape, int face, const Vector3d &p)
{
    Surface out;
    if (face == Top) {
        out.normal = Vector3d::UnitZ();
        out.s = p.x();
        out.t = p.y();
        return out;
    }
    out.t = p.z();
    switch (shape.type) {
    case CourseObject::Type::Box: {
        const double px = p.x() - shape.centre.x(), py = p.y() - shape.centre.y();
        const double lx = shape.cosYaw * px + shape.sinYaw * py, ly = -shape.sinYaw * px + shape.cosYaw * py;
        const Vector3d axisX(shape.cosYaw, shape.sinYaw, 0.0), axisY(-shape.sinYaw, shape.cosYaw, 0.0);
        switch (face) {
        case PlusX: out.normal = axisX; out.s = ly; break;
        case MinusX: out.normal = -axisX; out.s = -ly; break;
        case PlusY: out.normal = axisY; out.s = -lx; break;
        default: out.normal = -axisY; out.s = lx; break;
        }
        break;
    }
    case CourseObject::Type::Cylinder: {
        const double dx = p.x() - shape.centre.x(), dy = p.y() - shape.centre.y();
        out.normal = Vector3d(dx, dy, 0.0) * shape.inverseRadius;
        out.s = shape.radius * polarAngle(dy, dx); // arc length
        break;
    }
    case CourseObject::Type::Wall:
        out.normal = Vector3d(-shape.e.y(), shape.e.x(), 0.0) * shape.inverseLength;
        out.s = (p.head<2>() - shape.a).dot(shape.e) * shape.inverseLength; // along the wall from its first end
        out.twoSided = true;
        break;
    }
    return out;
}

// A fixed light from above, in front and to the left of the start: shading depends on the normal
// alone, never on the view.
double shading(const Vector3d &normal, bool twoSided)
{
    constexpr double lx = 0.48, ly = 0.36, lz = 0.8; // a unit vector
    const double c = normal.x() * lx + normal.y() * ly + normal.z() * lz;
    return 0.8 + 0.2 * (twoSided ? std::abs(c) : c);
}

// What every pixel of a render shares: the objects, the floor's and the sky's texture keys.
struct Scene {
    std::vector<Shape> shapes;
    SurfaceTexture floorTexture = SurfaceTexture::Noise;
    SurfaceKeys floorKeys{};
    std::array<std::array<std::uint64_t, 2>, 6> skyKeys{}; // per cube face: fine, coarse
    double skyFineInverseCell = 0, skyCoarseInverseCell = 0;
};

Scene makeScene(const Course &course)
{
    Scene scene;
    scene.shapes.reserve(course.objects.size());
    for (std::size_t i = 0; i < course.objects.size(); ++i)
        scene.shapes.push_back(prepare(course.objects[i], i, course.seed));
    scene.floorTexture = course.floorTexture;
    scene.floorKeys = surfaceKeys(course.seed, 0);
    for (std::size_t face = 0; face < scene.skyKeys.size(); ++face)
        for (std::size_t octave = 0; octave < 2; ++octave)
            scene.skyKeys[face][octave] = surfaceKey(course.seed, kSkySurface + face, octave);
    scene.skyFineInverseCell = course.camera.focalPx / kSkyFineCellPx;
    scene.skyCoarseInverseCell = course.camera.focalPx / kSkyCoarseCellPx;
    return scene;
}

// The sky: noise on the cube-map coordinates of the viewing direction (scale-free, so the
// direction needs no normalising; a ray's direction is the same in both views).
double skyGrey(NoiseMemo &memo, const Scene &scene, const Vector3d &d)
{
    const Vector3d a = d.cwiseAbs();
    int face = 0;
    double s = 0, t = 0;
    if (a.x() >= a.y() && a.x() >= a.z()) {
        face = d.x() > 0 ? 0 : 1;
        const double inverse = 1.0 / a.x();
        s = d.y() * inverse;
        t = d.z() * inverse;
    } else if (a.y() >= a.z()) {
        face = d.y() > 0 ? 2 : 3;
        const double inverse = 1.0 / a.y();
        s = d.x() * inverse;
        t = d.z() * inverse;
    } else {
        face = d.z() > 0 ? 4 : 5;
        const double inverse = 1.0 / a.z();
        s = d.x() * inverse;
        t = d.y() * inverse;
    }
    const auto &keys = scene.skyKeys[static_cast<std::size_t>(face)];
    return 165.0 + 40.0 * valueNoise(memo[0], keys[0], s, t, scene.skyFineInverseCell)
        + 25.0 * valueNoise(memo[1], keys[1], s, t, scene.skyCoarseInverseCell);
}

// ---- The cameras.

struct Rig {
    int width = 0, height = 0;
    double f = 0, fB = 0;
    Vector3d forward, right, down; // world directions of the camera axes z, x, y
    Vector3d leftOrigin, rightOrigin;
    Vector2d heading, leftward; // the robot's heading in the floor plane and its left
    std::vector<double> columnX; // (u + 0.5 - W/2) / f
};

Rig makeRig(const Course &course, const Pose2 &pose)
{
    const SimCamera &c = course.camera;
    Rig rig;
    rig.width = c.width;
    rig.height = c.height;
    rig.f = c.focalPx;
    rig.fB = c.focalPx * c.baselineM;
    const double psi = pose.headingDeg * kDegree, theta = c.pitchDeg * kDegree;
    const double cp = std::cos(psi), sp = std::sin(psi), ct = std::cos(theta), st = std::sin(theta);
    rig.heading = {cp, sp};
    rig.leftward = {-sp, cp};
    rig.forward = {ct * cp, ct * sp, -st};
    rig.right = {sp, -cp, 0.0};
    rig.down = {-st * cp, -st * sp, -ct}; // right x down = forward
    rig.leftOrigin = {pose.x, pose.y, c.heightM};
    rig.rightOrigin = rig.leftOrigin + c.baselineM * rig.right;
    rig.columnX.resize(static_cast<std::size_t>(c.width));
    for (int u = 0; u < c.width; ++u)
        rig.columnX[static_cast<std::size_t>(u)] = (u + 0.5 - c.width / 2.0) / c.focalPx;
    return rig;
}

// ---- Culling: the objects each image column can see. Every ray of a column points, seen from
// above, within a small interval of bearings; an object whose footprint's bearing interval misses
// it cannot be hit by any ray of the column.

struct Interval {
    double lo = 0, hi = 0;
    bool everywhere = false; // the camera stands on the footprint
};

double bearing(const Rig &rig, const Vector2d &v)
{
    return std::atan2(v.dot(rig.leftward), v.dot(rig.heading));
}

double wrapped(double angle)
{
    return std::remainder(angle, 2.0 * std::numbers::pi);
}

// The bearings (relative to the heading, counter-clockwise) under which a footprint is seen.
Interval bearingInterval(const Rig &rig, const Vector2d &eye, const Shape &shape)
{
    constexpr double kMargin = 1e-6;
    constexpr double kOnFootprint = 1e-9;
    Interval out;
    auto spanOf = [&](const Vector2d &centre, std::initializer_list<Vector2d> points) {
        const double middle = bearing(rig, centre - eye);
        double lo = 0, hi = 0;
        for (const Vector2d &p : points) {
            const double delta = wrapped(bearing(rig, p - eye) - middle);
            lo = std::min(lo, delta);
            hi = std::max(hi, delta);
        }
        out.lo = middle + lo - kMargin;
        out.hi = middle + hi + kMargin;
    };
    switch (shape.type) {
    case CourseObject::Type::Cylinder: {
        const double distance = (shape.centre - eye).norm();
        if (distance <= shape.radius + kOnFootprint) {
            out.everywhere = true;
            break;
        }
        const double middle = bearing(rig, shape.centre - eye), half = std::asin(shape.radius / distance);
        out.lo = middle - half - kMargin;
        out.hi = middle + half + kMargin;
        break;
    }
    case CourseObject::Type::Box: {
        const Vector2d ax = shape.half.x() * Vector2d(shape.cosYaw, shape.sinYaw);
        const Vector2d ay = shape.half.y() * Vector2d(-shape.sinYaw, shape.cosYaw);
        const Vector2d local = eye - shape.centre;
        const Vector2d l(local.dot(ax) / ax.squaredNorm(), local.dot(ay) / ay.squaredNorm());
        if (std::abs(l.x()) <= 1.0 + kOnFootprint && std::abs(l.y()) <= 1.0 + kOnFootprint) {
            out.everywhere = true;
            break;
        }
        const Vector2d c = shape.centre;
        spanOf(c, {c + ax + ay, c + ax - ay, c - ax + ay, c - ax - ay});
        break;
    }
    case CourseObject::Type::Wall: {
        const Vector2d b = shape.a + shape.e;
        const double along = std::clamp((eye - shape.a).dot(shape.e) / (shape.length * shape.length), 0.0, 1.0);
        if ((shape.a + along * shape.e - eye).norm() <= kOnFootprint) {
            out.everywhere = true;
            break;
        }
        spanOf(shape.a + 0.5 * shape.e, {shape.a, b});
        break;
    }
    }
    return out;
}

// Rows are culled in bands: under a pitch, the rays of one column fan out sideways from the top of
// the image to the bottom (seen from above), so a band's bearings are much narrower than the
// whole column's.
constexpr int kCullingBandRows = 32;

// For each band of rows and each column, the indices of the shapes its rays may hit, in course
// order (so that equal depths resolve the same way everywhere). Also, per object, the square of
// its footprint's distance from the camera seen from above: a ray whose horizontal part has
// squared length a meets it no nearer than sqrt(nearSquared / a), so it is skipped where something
// nearer was hit already (the floor below its foot, most often).
struct Culling {
    int width = 0;
    int bandRows = 1;
    std::vector<int> begin; // per band, width + 1 offsets into `shapes`
    std::vector<int> shapes;
    std::vector<double> nearSquared;

    std::pair<const int *, const int *> candidates(int band, int u) const
    {
        const std::size_t at = static_cast<std::size_t>(band) * (static_cast<std::size_t>(width) + 1) + static_cast<std::size_t>(u);
        return {shapes.data() + begin[at], shapes.data() + begin[at + 1]};
    }
};

Culling cull(const Rig &rig, const Vector3d &eye3, double pitchDeg, const std::vector<Shape> &shapes,
             const std::vector<CourseObject> &objects)
{
    const int w = rig.width;
    const Vector2d eye = eye3.head<2>();
    const double theta = pitchDeg * kDegree;
    Culling out;
    out.width = w;
    // Without a pitch every ray of a column has one bearing: one band does.
    out.bandRows = theta == 0.0 ? rig.height : kCullingBandRows;
    const int bands = (rig.height + out.bandRows - 1) / out.bandRows;

    std::vector<Interval> intervals(shapes.size());
    out.nearSquared.resize(shapes.size());
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        intervals[k] = bearingInterval(rig, eye, shapes[k]);
        const double near = footprintDistance(objects[k], eye.x(), eye.y());
        out.nearSquared[k] = near * near * (1.0 - 1e-12); // never skip a hit for rounding
    }

    out.begin.assign(static_cast<std::size_t>(bands) * (static_cast<std::size_t>(w) + 1), 0);
    std::vector<double> colLo(static_cast<std::size_t>(w)), colHi(static_cast<std::size_t>(w));
    std::vector<std::array<std::pair<int, int>, 3>> ranges(shapes.size()); // columns [first, last] per shift
    std::vector<int> count(static_cast<std::size_t>(w), 0);
    for (int band = 0; band < bands; ++band) {
        const int v0 = band * out.bandRows, v1 = std::min(rig.height, v0 + out.bandRows);
        // Seen from above, the ray (x, y) of the camera points along (cos t - y sin t) heading - x left.
        const double yTop = (v0 + 0.5 - rig.height / 2.0) / rig.f, yBottom = (v1 - 0.5 - rig.height / 2.0) / rig.f;
        const double c0 = std::cos(theta) - yTop * std::sin(theta), c1 = std::cos(theta) - yBottom * std::sin(theta);
        const double cMin = std::min(c0, c1), cMax = std::max(c0, c1);
        const bool seesAll = cMin <= 1e-9; // some rays look straight down or backwards
        // Each column's bearings; both ends fall as u grows.
        for (int u = 0; u < w; ++u) {
            const double x = rig.columnX[static_cast<std::size_t>(u)];
            const double b0 = std::atan2(-x, cMin), b1 = std::atan2(-x, cMax);
            colLo[static_cast<std::size_t>(u)] = std::min(b0, b1);
            colHi[static_cast<std::size_t>(u)] = std::max(b0, b1);
        }
        std::fill(count.begin(), count.end(), 0);
        for (std::size_t k = 0; k < shapes.size(); ++k) {
            for (int shift = -1; shift <= 1; ++shift) {
                std::pair<int, int> &r = ranges[k][static_cast<std::size_t>(shift + 1)];
                r = {0, -1};
                if (seesAll || intervals[k].everywhere) {
                    if (shift == 0)
                        r = {0, w - 1};
                    continue;
                }
                const double lo = intervals[k].lo + shift * 2.0 * std::numbers::pi;
                const double hi = intervals[k].hi + shift * 2.0 * std::numbers::pi;
                // Columns overlap [lo, hi] where colLo <= hi (u from some first on) and colHi >= lo
                // (u up to some last).
                const auto first = std::partition_point(colLo.begin(), colLo.end(), [&](double b) { return b > hi; });
                const auto end = std::partition_point(colHi.begin(), colHi.end(), [&](double b) { return b >= lo; });
                r = {static_cast<int>(first - colLo.begin()), static_cast<int>(end - colHi.begin()) - 1};
            }
            // The three shifted ranges cannot overlap (each interval is narrower than a turn).
            for (const auto &r : ranges[k])
                for (int u = r.first; u <= r.second; ++u)
                    ++count[static_cast<std::size_t>(u)];
        }
        const std::size_t row = static_cast<std::size_t>(band) * (static_cast<std::size_t>(w) + 1);
        out.begin[row] = static_cast<int>(out.shapes.size());
        for (int u = 0; u < w; ++u)
            out.begin[row + static_cast<std::size_t>(u) + 1] = out.begin[row + static_cast<std::size_t>(u)] + count[static_cast<std::size_t>(u)];
        std::vector<int> fill(out.begin.begin() + static_cast<std::ptrdiff_t>(row),
                              out.begin.begin() + static_cast<std::ptrdiff_t>(row) + w);
        out.shapes.resize(static_cast<std::size_t>(out.begin[row + static_cast<std::size_t>(w)]));
        for (std::size_t k = 0; k < shapes.size(); ++k)
            for (const auto &r : ranges[k])
                for (int u = r.first; u <= r.second; ++u)
                    out.shapes[static_cast<std::size_t>(fill[static_cast<std::size_t>(u)]++)] = static_cast<int>(k);
    }
    return out;
}

// ---- One view.

struct ViewJob {
    const Rig *rig = nullptr;
    const Scene *scene = nullptr;
    const Culling *culling = nullptr;
    Vector3d origin;
    cv::Mat *grey = nullptr;
    cv::Mat *disparity = nullptr; // left view only
    cv::Mat *objectId = nullptr;  // left view only
};

void renderRow(const ViewJob &job, int v)
{
    const Rig &rig = *job.rig;
    const Scene &scene = *job.scene;
    const std::vector<Shape> &shapes = scene.shapes;
    const Culling &culling = *job.culling;
    const int band = v / culling.bandRows;
    const Vector3d &o = job.origin;
    const Vector3d base = rig.forward + ((v + 0.5 - rig.height / 2.0) / rig.f) * rig.down;
    const Vector3d offsetFromLeft = o - rig.leftOrigin;

    // The camera has no roll, so its x axis is level: every ray of a row has the same z and meets
    // the floor at the same depth, where a pixel covers Z / f along the baseline.
    double floorDepth = base.z() < 0.0 ? -o.z() / base.z() : kInfinity;
    if (!(floorDepth <= kMaxSurfaceDepthM))
        floorDepth = kInfinity;
    const double floorInverseDepth = 1.0 / floorDepth;
    const double floorInverseFootprint = rig.f * floorInverseDepth;
    const OctaveShares floorShares = octaveShares(floorInverseFootprint);
    const double floorShading = shading(Vector3d::UnitZ(), false);

    auto *grey = job.grey->ptr<std::uint8_t>(v);
    float *disparity = job.disparity ? job.disparity->ptr<float>(v) : nullptr;
    int *objectId = job.objectId ? job.objectId->ptr<int>(v) : nullptr;
    NoiseMemo memo{};

    for (int u = 0; u < rig.width; ++u) {
        const Vector3d d = base + rig.columnX[static_cast<std::size_t>(u)] * rig.right;
        const double horizontalSquared = d.x() * d.x() + d.y() * d.y();

        double best = floorDepth;
        int hitShape = -1; // -1: the floor when best is finite
        int hitFace = Top;
        const auto [first, last] = culling.candidates(band, u);
        for (const int *k = first; k != last; ++k) {
            if (culling.nearSquared[static_cast<std::size_t>(*k)] >= best * best * horizontalSquared)
                continue;
            int face = Side;
            const double t = intersect(shapes[static_cast<std::size_t>(*k)], o, d, best, face);
            if (t < best && t <= kMaxSurfaceDepthM) {
                best = t;
                hitShape = *k;
                hitFace = face;
            }
        }

        if (best == kInfinity) {
            grey[u] = cv::saturate_cast<std::uint8_t>(skyGrey(memo, scene, d));
            if (disparity) {
                disparity[u] = 0.0f;
                objectId[u] = kSkyId;
            }
            continue;
        }

        const Vector3d p = o + best * d;
        const double inverseDepth = hitShape < 0 ? floorInverseDepth : 1.0 / best;
        double value;
        if (hitShape < 0) {
            value = surfaceGrey(memo, scene.floorTexture, scene.floorKeys, p.x(), p.y(), floorInverseFootprint,
                                floorShares, kFloorPlainGrey)
                * floorShading;
        } else {
            const Shape &shape = shapes[static_cast<std::size_t>(hitShape)];
            const Surface surface = surfaceAt(shape, hitFace, p);
            // The footprint of a pixel along the baseline as the left camera sees p, so that both
            // views give p the same grey: (Z / f) |r - w (n.r) / (n.w)|, w = (p - left origin) / Z.
            const Vector3d fromLeft = d + offsetFromLeft * inverseDepth;
            const double nw = surface.normal.dot(fromLeft);
            double inverseFootprint = 0.0;
            if (std::abs(nw) > 1e-9) {
                const double stretch = (rig.right - fromLeft * (surface.normal.dot(rig.right) / nw)).norm();
                inverseFootprint = rig.f * inverseDepth / stretch;
            }
            value = surfaceGrey(memo, shape.texture, shape.keys[static_cast<std::size_t>(hitFace)], surface.s, surface.t,
                                inverseFootprint, octaveShares(inverseFootprint), shape.plainGrey)
                * shading(surface.normal, surface.twoSided);
        }
        grey[u] = cv::saturate_cast<std::uint8_t>(value);
        if (disparity) {
            disparity[u] = static_cast<float>(rig.fB * inverseDepth);
            objectId[u] = hitShape < 0 ? kFloorId : shapes[static_cast<std::size_t>(hitShape)].id;
        }
    }
}

} // namespace

// Frames handed out before, kept to be rendered into again once nobody else holds their images.
struct CourseRenderer::FramePool {
    static constexpr std::size_t kFrames = 4; // a frame in use downstream, one being rendered, spares
    std::mutex mutex;
    std::vector<RenderedFrame> frames;
};

namespace {

// Whether only the pool still refers to the image's memory. OpenCV counts the references with
// atomic acquire-release additions, so an atomic load here orders every reader's last access
// before our writes.
bool onlyPoolHolds(const cv::Mat &image)
{
    return image.u != nullptr && std::atomic_ref<int>(image.u->refcount).load(std::memory_order_acquire) == 1;
}

bool reusable(const RenderedFrame &frame, int width, int height)
{
    return frame.left.cols == width && frame.left.rows == height && onlyPoolHolds(frame.left)
        && onlyPoolHolds(frame.right) && onlyPoolHolds(frame.disparity) && onlyPoolHolds(frame.objectId);
}

} // namespace

CourseRenderer::CourseRenderer(Course course)
    : m_course(std::move(course))
    , m_pool(std::make_unique<FramePool>())
{
}

CourseRenderer::~CourseRenderer() = default;

CourseRenderer::CourseRenderer(const CourseRenderer &other)
    : m_course(other.m_course)
    , m_pool(std::make_unique<FramePool>())
{
}

CourseRenderer &CourseRenderer::operator=(const CourseRenderer &other)
{
    if (this != &other) {
        m_course = other.m_course;
        m_pool = std::make_unique<FramePool>();
    }
    return *this;
}

CourseRenderer::CourseRenderer(CourseRenderer &&other) noexcept = default;
CourseRenderer &CourseRenderer::operator=(CourseRenderer &&other) noexcept = default;

RenderedFrame CourseRenderer::render(const Pose2 &pose) const
{
    const int width = m_course.camera.width, height = m_course.camera.height;
    RenderedFrame frame;
    if (m_pool) {
        const std::lock_guard lock(m_pool->mutex);
        // Taken under the lock: another render() then sees these images shared and skips them.
        const auto free = std::ranges::find_if(m_pool->frames, [&](const RenderedFrame &f) { return reusable(f, width, height); });
        if (free != m_pool->frames.end()) {
            frame = *free;
        } else {
            frame.left.create(height, width, CV_8UC1);
            frame.right.create(height, width, CV_8UC1);
            frame.disparity.create(height, width, CV_32FC1);
            frame.objectId.create(height, width, CV_32SC1);
            if (m_pool->frames.size() < FramePool::kFrames)
                m_pool->frames.push_back(frame);
        }
    }
    renderInto(pose, frame);
    return frame;
}

void CourseRenderer::renderInto(const Pose2 &pose, RenderedFrame &frame) const
{
    const Rig rig = makeRig(m_course, pose);
    const Scene scene = makeScene(m_course);
    const double pitch = m_course.camera.pitchDeg;
    const Culling leftCulling = cull(rig, rig.leftOrigin, pitch, scene.shapes, m_course.objects);
    const Culling rightCulling = cull(rig, rig.rightOrigin, pitch, scene.shapes, m_course.objects);

    frame.left.create(rig.height, rig.width, CV_8UC1);
    frame.right.create(rig.height, rig.width, CV_8UC1);
    frame.disparity.create(rig.height, rig.width, CV_32FC1);
    frame.objectId.create(rig.height, rig.width, CV_32SC1);

    const ViewJob left{&rig, &scene, &leftCulling, rig.leftOrigin, &frame.left, &frame.disparity, &frame.objectId};
    const ViewJob right{&rig, &scene, &rightCulling, rig.rightOrigin, &frame.right, nullptr, nullptr};
    // Rows of both views in one loop; each pixel is computed on its own, so the split does not
    // change a byte.
    const int rows = rig.height;
    cv::parallel_for_(
        cv::Range(0, 2 * rows),
        [&](const cv::Range &range) {
            for (int r = range.start; r < range.end; ++r)
                renderRow(r < rows ? left : right, r < rows ? r : r - rows);
        },
        std::max(1.0, 2.0 * rows / 16.0));
}

StereoCalibration courseCalibration(const Course &course)
{
    const SimCamera &c = course.camera;
    const double f = c.focalPx, b = c.baselineM;
    const double cx = c.width / 2.0 - 0.5, cy = c.height / 2.0 - 0.5;
    StereoCalibration calibration;
    calibration.imageSize = {c.width, c.height};
    Eigen::Matrix3d k;
    k << f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0;
    calibration.K1 = k;
    calibration.K2 = k;
    calibration.D1.resize(0);
    calibration.D2.resize(0);
    calibration.R.setIdentity();
    calibration.T = Eigen::Vector3d(-b, 0.0, 0.0);
    calibration.R1.setIdentity();
    calibration.R2.setIdentity();
    calibration.P1.setZero();
    calibration.P1.leftCols<3>() = k;
    calibration.P2.setZero();
    calibration.P2.leftCols<3>() = k;
    calibration.P2(0, 3) = -f * b;
    // cv::stereoRectify's Q with zero disparity: (x, y, d) -> (x - cx, y - cy, f, d / B).
    calibration.Q.setZero();
    calibration.Q(0, 0) = 1.0;
    calibration.Q(0, 3) = -cx;
    calibration.Q(1, 1) = 1.0;
    calibration.Q(1, 3) = -cy;
    calibration.Q(2, 3) = f;
    calibration.Q(3, 2) = 1.0 / b;
    calibration.source = course.source;
    return calibration;
}

} // namespace stereoavoid
