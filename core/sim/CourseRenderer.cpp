#include "core/sim/CourseRenderer.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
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

// The lattice cell an octave's samples fell in last, with what its bilinear interpolation needs.
// Neighbouring pixels mostly fall in the same cell (an octave is drawn only where a cell spans 1.5
// pixels or more), which a test of the interpolation weights finds without converting to
// integers. A memo of a pure function, used with one surface key at a time: the greys do not
// depend on what it holds.
struct NoiseCell {
    double x0 = std::numeric_limits<double>::quiet_NaN(); // the cell's corner, i and j as doubles;
    double y0 = std::numeric_limits<double>::quiet_NaN(); // NaN: no cell yet
    std::int64_t i = 0, j = 0;
    double v00 = 0, v10 = 0, v01 = 0, v11 = 0; // lattice values at the corners
    double dTop = 0, dBottom = 0;              // v10 - v00 and v11 - v01
};

// Moves the cell to (x, y)'s: i = floor(x), j = floor(y). A row mostly steps into a neighbouring
// cell, which shares an edge with the last one: only the two new corners are hashed then (steps
// are compared in unsigned arithmetic, as the lattice terms wrap: i + 1's is i's plus kLatticeX).
// Out of the pixel loops' way, as it runs for a fraction of the samples only.
[[gnu::noinline]] void moveCell(NoiseCell &c, std::uint64_t key, double x, double y)
{
    const std::int64_t i = floorToInt(x), j = floorToInt(y);
    const std::uint64_t x0 = static_cast<std::uint64_t>(i) * kLatticeX, x1 = x0 + kLatticeX;
    const std::uint64_t y0 = static_cast<std::uint64_t>(j) * kLatticeY, y1 = y0 + kLatticeY;
    const std::uint64_t di = static_cast<std::uint64_t>(i) - static_cast<std::uint64_t>(c.i);
    const std::uint64_t dj = static_cast<std::uint64_t>(j) - static_cast<std::uint64_t>(c.j);
    const bool had = !std::isnan(c.x0);
    if (had && di == 0 && dj == 0) {
        // The same cell after all: valueNoise's test refuses x - x0 == -0.0, and a difference
        // that rounds up to 1.
    } else if (had && dj == 0 && di == 1) {
        c.v00 = c.v10;
        c.v01 = c.v11;
        c.v10 = latticeValue(key, x1, y0);
        c.v11 = latticeValue(key, x1, y1);
    } else if (had && dj == 0 && di == ~std::uint64_t{0}) {
        c.v10 = c.v00;
        c.v11 = c.v01;
        c.v00 = latticeValue(key, x0, y0);
        c.v01 = latticeValue(key, x0, y1);
    } else if (had && di == 0 && dj == 1) {
        c.v00 = c.v01;
        c.v10 = c.v11;
        c.v01 = latticeValue(key, x0, y1);
        c.v11 = latticeValue(key, x1, y1);
    } else if (had && di == 0 && dj == ~std::uint64_t{0}) {
        c.v01 = c.v00;
        c.v11 = c.v10;
        c.v00 = latticeValue(key, x0, y0);
        c.v10 = latticeValue(key, x1, y0);
    } else {
        c.v00 = latticeValue(key, x0, y0);
        c.v10 = latticeValue(key, x1, y0);
        c.v01 = latticeValue(key, x0, y1);
        c.v11 = latticeValue(key, x1, y1);
    }
    c.i = i;
    c.j = j;
    c.x0 = static_cast<double>(i);
    c.y0 = static_cast<double>(j);
    c.dTop = c.v10 - c.v00;
    c.dBottom = c.v11 - c.v01;
}

// Value noise at (x, y) in cells (the coordinates already multiplied by the inverse cell size):
// the lattice values at the corners of its cell, interpolated bilinearly.
[[gnu::always_inline]] inline double valueNoise(NoiseCell &c, std::uint64_t key, double x, double y)
{
    double ax = x - c.x0, ay = y - c.y0;
    // Where the rounded x - x0 lies in [0, 1), so does the exact one (a negative difference this
    // small is exact, and rounding keeps 1 a bound): floor(x) == x0, the cell's. That is where ax's
    // bits, read as an unsigned integer, are below 1.0's: one comparison for both weights. Refused
    // are -0.0 and NaN too; moveCell then decides as floorToInt does.
    constexpr std::uint64_t kOne = std::bit_cast<std::uint64_t>(1.0);
    if (std::max(std::bit_cast<std::uint64_t>(ax), std::bit_cast<std::uint64_t>(ay)) >= kOne) [[unlikely]] {
        moveCell(c, key, x, y);
        ax = x - c.x0;
        ay = y - c.y0;
    }
    const double top = c.v00 + ax * c.dTop, bottom = c.v01 + ax * c.dBottom;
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

// The checker's grey at (s, t) (metres), faded where a pixel covers too much of a square, as the
// noise's octaves are. (Noise is drawn by the shading passes below, octave by octave.)
double checkerGrey(double s, double t, double inverseFootprint)
{
    const std::int64_t i = floorToInt(s * (1.0 / kCheckerCellM)), j = floorToInt(t * (1.0 / kCheckerCellM));
    const double sign = ((i + j) & 1) == 0 ? 1.0 : -1.0;
    return kNoiseMean + sign * kCheckerAmplitude * survivingShare(kCheckerCellM * inverseFootprint);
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

// What an object's intersection tests share over all the rays from one camera at o: the terms of
// the tests below that depend on the camera alone, computed once, as the tests computed them.
struct ShapeFromCamera {
    double px = 0, py = 0;         // box: the camera in the box's frame
    double ox = 0, oy = 0;         // cylinder: the camera relative to the centre
    double offsetSquared = 0;      // cylinder: ox^2 + oy^2 - r^2
    double qx = 0, qy = 0, qe = 0; // wall: its first end relative to the camera, and q x e
};

double cross2(double ax, double ay, double bx, double by)
{
    return ax * by - ay * bx;
}

ShapeFromCamera shapeFromCamera(const Shape &shape, const Vector3d &o)
{
    ShapeFromCamera out;
    switch (shape.type) {
    case CourseObject::Type::Box: {
        const double px = o.x() - shape.centre.x(), py = o.y() - shape.centre.y();
        out.px = shape.cosYaw * px + shape.sinYaw * py;
        out.py = -shape.sinYaw * px + shape.cosYaw * py;
        break;
    }
    case CourseObject::Type::Cylinder:
        out.ox = o.x() - shape.centre.x();
        out.oy = o.y() - shape.centre.y();
        out.offsetSquared = out.ox * out.ox + out.oy * out.oy - shape.radius * shape.radius;
        break;
    case CourseObject::Type::Wall:
        out.qx = shape.a.x() - o.x();
        out.qy = shape.a.y() - o.y();
        out.qe = cross2(out.qx, out.qy, shape.e.x(), shape.e.y());
        break;
    }
    return out;
}

// Rays are origin + t dir with dir's component along the optical axis 1, so t is the depth Z.
// Each test returns t, or infinity for no hit; `nearest` is the nearest hit so far, so that a
// farther one can be dropped early.
double intersectBox(const Shape &b, const ShapeFromCamera &from, const Vector3d &o, const Vector3d &d, int &face)
{
    const std::array<double, 3> p{from.px, from.py, o.z()};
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

// a is the ray's horizontal part squared, d.x^2 + d.y^2.
double intersectCylinder(const Shape &c, const ShapeFromCamera &from, const Vector3d &o, const Vector3d &d, double a,
                         int &face)
{
    const double ox = from.ox, oy = from.oy;
    if (a > 0.0) {
        const double b = ox * d.x() + oy * d.y();
        const double disc = b * b - a * from.offsetSquared;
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

double intersectWall(const Shape &w, const ShapeFromCamera &from, const Vector3d &o, const Vector3d &d, double nearest)
{
    const double denominator = cross2(d.x(), d.y(), w.e.x(), w.e.y());
    if (denominator == 0.0) // seen edge on: zero thickness
        return kInfinity;
    // t = (q x e) / denominator: what its tests below refuse can mostly be told before dividing.
    // It is not positive where the signs differ (or q x e is 0), and it is at least `nearest`
    // where |q x e| >= nearest |denominator| with a margin far beyond the rounding of the division.
    const double qe = from.qe;
    if (!((qe > 0.0 && denominator > 0.0) || (qe < 0.0 && denominator < 0.0)))
        return kInfinity;
    if (std::abs(qe) >= nearest * std::abs(denominator) * (1.0 + 1e-9))
        return kInfinity;
    const double inverse = 1.0 / denominator;
    const double t = qe * inverse;
    if (t <= 0.0 || t >= nearest)
        return kInfinity;
    const double s = cross2(from.qx, from.qy, d.x(), d.y()) * inverse;
    if (s < 0.0 || s > 1.0)
        return kInfinity;
    const double z = o.z() + t * d.z();
    return z >= 0.0 && z <= w.height ? t : kInfinity;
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
// direction needs no normalising; a ray's direction is the same in both views), 165 + 40 fine + 25
// coarse.
constexpr double kSkyMeanGrey = 165.0;
constexpr std::array<double, 2> kSkyAmplitudes{40.0, 25.0}; // fine, coarse
// Per cube face and octave (fine, coarse): each face has its own keys.
using SkyMemo = std::array<std::array<NoiseCell, 2>, 6>;

// The cube face d points to, and d's coordinates (s, t) on it.
int skyCoordinates(const Vector3d &d, double &s, double &t)
{
    const Vector3d a = d.cwiseAbs();
    if (a.x() >= a.y() && a.x() >= a.z()) {
        const double inverse = 1.0 / a.x();
        s = d.y() * inverse;
        t = d.z() * inverse;
        return d.x() > 0 ? 0 : 1;
    }
    if (a.y() >= a.z()) {
        const double inverse = 1.0 / a.y();
        s = d.x() * inverse;
        t = d.z() * inverse;
        return d.y() > 0 ? 2 : 3;
    }
    const double inverse = 1.0 / a.z();
    s = d.x() * inverse;
    t = d.y() * inverse;
    return d.z() > 0 ? 4 : 5;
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

// For each band of rows, the objects its rays may hit, each with the columns where it may: spans
// in course order, so that every pixel meets its candidates in course order (equal depths then
// resolve the same way everywhere). Also, per object, the square of its footprint's distance from
// the camera seen from above: a ray whose horizontal part has squared length a meets it no nearer
// than sqrt(nearSquared / a), so it is skipped where something nearer was hit already (the floor
// below its foot, most often).
//
// And a test for rays that climb (d.z > 0), above the horizon: such a ray is at least
// o.z + d.z sqrt(near^2 / a) high when it reaches the footprint, so it passes over an object lower
// than that: skipped where upNearSquared d.z^2 > riseSquared a, rise being the object's height
// above the camera (riseSquared -1 for an object below the camera: every climbing ray passes over
// it). The margins (1e-5 of the distance, a tenth of a millimetre of height, nothing within a
// millimetre of a footprint or of a wall's line) are far beyond the rounding of the intersection
// tests (a cylinder grazed at 50 m is off by a micrometre at most), so a skipped object is one
// they would have missed: the sky costs next to no tests.
struct Culling {
    struct Span {
        int shape, first, last; // columns first..last
    };
    struct Object {
        Interval bearings;
        ShapeFromCamera from;
        double nearSquared = 0;
        double upNearSquared = 0, riseSquared = 0; // 0, 0: never skipped
    };
    int bandRows = 1;
    std::vector<Object> objects;         // per shape
    std::vector<std::vector<Span>> bands; // per band of rows

    std::pair<const Span *, const Span *> spansOf(int band) const
    {
        const std::vector<Span> &spans = bands[static_cast<std::size_t>(band)];
        return {spans.data(), spans.data() + spans.size()};
    }
};

// The per-object part, for the camera at eye3; the bands' spans come from cullBand.
void prepareCulling(Culling &out, const Rig &rig, double pitchDeg, const Vector3d &eye3, const std::vector<Shape> &shapes,
                    const std::vector<CourseObject> &objects)
{
    // Without a pitch every ray of a column has one bearing: one band does.
    out.bandRows = pitchDeg * kDegree == 0.0 ? rig.height : kCullingBandRows;
    out.bands.resize(static_cast<std::size_t>((rig.height + out.bandRows - 1) / out.bandRows));
    const Vector2d eye = eye3.head<2>();
    constexpr double kSkyMarginM = 1e-4, kSkyMinimumDistanceM = 1e-3;
    out.objects.assign(shapes.size(), {});
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        const Shape &shape = shapes[k];
        Culling::Object &c = out.objects[k];
        c.bearings = bearingInterval(rig, eye, shape);
        c.from = shapeFromCamera(shape, eye3);
        const double near = footprintDistance(objects[k], eye.x(), eye.y());
        c.nearSquared = near * near * (1.0 - 1e-12); // never skip a hit for rounding
        const double rise = shape.height + kSkyMarginM - eye3.z();
        bool farEnough = near >= kSkyMinimumDistanceM;
        if (shape.type == CourseObject::Type::Wall) // from the wall's line too, where its t is exact
            farEnough = farEnough
                && std::abs(cross2(eye.x() - shape.a.x(), eye.y() - shape.a.y(), shape.e.x(), shape.e.y()))
                        * shape.inverseLength
                    >= kSkyMinimumDistanceM;
        if (rise <= 0.0) {
            c.riseSquared = -1.0;
        } else if (farEnough) {
            const double upNear = near * (1.0 - 1e-5);
            c.upNearSquared = upNear * upNear;
            c.riseSquared = rise * rise;
        }
    }
}

// The spans of one band of rows for both cameras: the bearings of each column's rays in the band
// (the same for both), then the columns each object's bearings overlap.
void cullBand(int band, const Rig &rig, double pitchDeg, std::array<Culling *, 2> views)
{
    const int w = rig.width;
    const double theta = pitchDeg * kDegree;
    const int bandRows = views[0]->bandRows;
    const int v0 = band * bandRows, v1 = std::min(rig.height, v0 + bandRows);
    // Seen from above, the ray (x, y) of the camera points along (cos t - y sin t) heading - x left.
    const double yTop = (v0 + 0.5 - rig.height / 2.0) / rig.f, yBottom = (v1 - 0.5 - rig.height / 2.0) / rig.f;
    const double c0 = std::cos(theta) - yTop * std::sin(theta), c1 = std::cos(theta) - yBottom * std::sin(theta);
    const double cMin = std::min(c0, c1), cMax = std::max(c0, c1);
    const bool seesAll = cMin <= 1e-9; // some rays look straight down or backwards
    // Each column's bearings; both ends fall as u grows.
    std::vector<double> colLo(static_cast<std::size_t>(w)), colHi(static_cast<std::size_t>(w));
    for (int u = 0; u < w; ++u) {
        const double x = rig.columnX[static_cast<std::size_t>(u)];
        const double b0 = std::atan2(-x, cMin), b1 = std::atan2(-x, cMax);
        colLo[static_cast<std::size_t>(u)] = std::min(b0, b1);
        colHi[static_cast<std::size_t>(u)] = std::max(b0, b1);
    }
    for (Culling *view : views) {
        std::vector<Culling::Span> &spans = view->bands[static_cast<std::size_t>(band)];
        spans.clear();
        for (std::size_t k = 0; k < view->objects.size(); ++k) {
            const Interval &bearings = view->objects[k].bearings;
            if (seesAll || bearings.everywhere) {
                spans.push_back({static_cast<int>(k), 0, w - 1});
                continue;
            }
            // The three shifted ranges cannot overlap (each interval is narrower than a turn).
            for (int shift = -1; shift <= 1; ++shift) {
                const double lo = bearings.lo + shift * 2.0 * std::numbers::pi;
                const double hi = bearings.hi + shift * 2.0 * std::numbers::pi;
                // Columns overlap [lo, hi] where colLo <= hi (u from some first on) and colHi >= lo
                // (u up to some last).
                const auto first = std::partition_point(colLo.begin(), colLo.end(), [&](double b) { return b > hi; });
                const auto end = std::partition_point(colHi.begin(), colHi.end(), [&](double b) { return b >= lo; });
                const int firstColumn = static_cast<int>(first - colLo.begin());
                const int lastColumn = static_cast<int>(end - colHi.begin()) - 1;
                if (firstColumn <= lastColumn)
                    spans.push_back({static_cast<int>(k), firstColumn, lastColumn});
            }
        }
    }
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

// A row is rendered in passes over arrays, one value per pixel (structure of arrays): the rays and
// their hits, then the greys of the sky's, the floor's and the objects' pixels, each a few stages
// of one loop each. A pixel's grey is a long chain of dependent divisions, square roots and noise
// look-ups; in stages, the processor overlaps many pixels' chains (and the simple stages
// vectorise) instead of waiting on each, and a surface's noise memo carries on over the row
// however often other surfaces cut it. Every pixel is still computed on its own, by the same
// operations in the same order, so the bytes are those of a pixel-by-pixel loop. Reused by the
// rows one worker renders.
struct RowScratch {
    std::vector<double> dx, dy, dz, horizontalSquared; // the ray directions, per column
    std::vector<double> depth;                         // the hit's t, its depth Z; infinity for the sky
    std::vector<int> shape;                            // index into scene.shapes; -1: the floor or the sky
    std::vector<int> face;
    // The columns of the sky's, the floor's and the objects' pixels, in order; the stages below
    // index their arrays by position in these lists.
    std::vector<int> skyColumns, floorColumns, objectColumns; // of these, the first skies, floors, objects
    int skies = 0, floors = 0, objects = 0;
    std::vector<double> rayX, rayY, rayZ, hitDepth, inverseDepth; // an object's pixels' rays and depths
    std::vector<double> wx, wy, wz, nw, along;                     // the hit point, then the footprint's terms
    std::vector<double> s, t, nx, ny, nz;                          // texture coordinates and normal
    std::vector<double> inverseFootprint, grey;
    std::vector<int> skyFace, surface; // sky: the cube face; objects: shape * FaceCount + face
    std::vector<unsigned char> twoSided;
    std::vector<const SurfaceKeys *> noiseKeys;

    void resize(std::size_t width)
    {
        for (auto *v : {&dx, &dy, &dz, &horizontalSquared, &depth, &rayX, &rayY, &rayZ, &hitDepth, &inverseDepth, &wx, &wy,
                        &wz, &nw, &along, &s, &t, &nx, &ny, &nz, &inverseFootprint, &grey})
            v->resize(width);
        for (auto *v : {&shape, &face, &skyFace, &surface})
            v->resize(width);
        twoSided.resize(width);
        noiseKeys.resize(width);
        for (auto *v : {&skyColumns, &floorColumns, &objectColumns})
            v->resize(width);
    }
};

// What the passes over one row share.
struct Row {
    const ViewJob *job = nullptr;
    RowScratch *scratch = nullptr;
    Vector3d base; // the row's rays are base + x right
    int band = 0;
    double floorDepth = kInfinity, floorInverseDepth = 0, floorInverseFootprint = 0;
    OctaveShares floorShares{};
    std::uint8_t *grey = nullptr;
    float *disparity = nullptr; // left view only
    int *objectId = nullptr;    // left view only
};

// The rays, and their nearest hits among the floor (at floorDepth for the whole row) and the
// objects the culling leaves to each column: object by object (in course order) over its columns,
// so that each test's loop runs over pixels that do not wait on one another.
void findHits(const Row &row)
{
    const ViewJob &job = *row.job;
    const Rig &rig = *job.rig;
    RowScratch &r = *row.scratch;
    const Vector3d &o = job.origin;
    const int w = rig.width;
    double *const dx = r.dx.data(), *const dy = r.dy.data(), *const dz = r.dz.data();
    double *const horizontalSquared = r.horizontalSquared.data(), *const depth = r.depth.data();
    int *const hitShape = r.shape.data(), *const hitFace = r.face.data();
    const double *const columnX = rig.columnX.data();
    const Vector3d base = row.base, right = rig.right;
    const double floorDepth = row.floorDepth;
#pragma omp simd
    for (int u = 0; u < w; ++u) {
        // base + x right, as Eigen computes it: component by component.
        dx[u] = base.x() + columnX[u] * right.x();
        dy[u] = base.y() + columnX[u] * right.y();
        dz[u] = base.z() + columnX[u] * right.z();
        horizontalSquared[u] = dx[u] * dx[u] + dy[u] * dy[u];
        depth[u] = floorDepth; // the floor where it is finite, else the sky
        hitShape[u] = -1;
        hitFace[u] = Top;
    }

    const Culling &culling = *job.culling;
    const std::vector<Shape> &shapes = job.scene->shapes;
    const auto [first, last] = culling.spansOf(row.band);
    // base.z + x 0: every ray of the row has d.z == base.z where that is not 0.
    const double rowZ = base.z();
    const bool climbs = rowZ > 0.0;
    for (const Culling::Span *span = first; span != last; ++span) {
        const auto k = static_cast<std::size_t>(span->shape);
        const Shape &shape = shapes[k];
        const Culling::Object &cull = culling.objects[k];
        const double nearSquared = cull.nearSquared, riseSquared = cull.riseSquared;
        // The climbing rays' test: d.z is the row's (right.z is 0), so its side is too.
        const double climb = climbs ? cull.upNearSquared * (rowZ * rowZ) : -kInfinity;
        auto scan = [&](auto &&intersectOne) {
            for (int u = span->first; u <= span->last; ++u) {
                const double best = depth[u];
                if (nearSquared >= best * best * horizontalSquared[u])
                    continue;
                if (climb > riseSquared * horizontalSquared[u])
                    continue;
                int face = Side;
                const double t = intersectOne(Vector3d(dx[u], dy[u], dz[u]), horizontalSquared[u], best, face);
                if (t < best && t <= kMaxSurfaceDepthM) {
                    depth[u] = t;
                    hitShape[u] = span->shape;
                    hitFace[u] = face;
                }
            }
        };
        const ShapeFromCamera &from = cull.from;
        switch (shape.type) {
        case CourseObject::Type::Box:
            scan([&](const Vector3d &d, double, double, int &face) { return intersectBox(shape, from, o, d, face); });
            break;
        case CourseObject::Type::Cylinder:
            scan([&](const Vector3d &d, double a, double, int &face) {
                return intersectCylinder(shape, from, o, d, a, face);
            });
            break;
        case CourseObject::Type::Wall:
            scan([&](const Vector3d &d, double, double nearest, int &) { return intersectWall(shape, from, o, d, nearest); });
            break;
        }
    }
}

void shadeSky(const Row &row)
{
    const Scene &scene = *row.job->scene;
    RowScratch &r = *row.scratch;
    const int *const columns = r.skyColumns.data();
    const int n = r.skies;
    double *const s = r.s.data(), *const t = r.t.data(), *const g = r.grey.data();
    int *const skyFace = r.skyFace.data();
    for (int i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(columns[i]);
        skyFace[i] = skyCoordinates(Vector3d(r.dx[u], r.dy[u], r.dz[u]), s[i], t[i]);
        g[i] = kSkyMeanGrey;
    }
    // One octave after the other: 165 + 40 fine + 25 coarse, in that order.
    SkyMemo memo{};
    for (std::size_t octave = 0; octave < 2; ++octave) {
        const double inverseCell = octave == 0 ? scene.skyFineInverseCell : scene.skyCoarseInverseCell;
        const double amplitude = kSkyAmplitudes[octave];
        for (int i = 0; i < n; ++i) {
            const auto face = static_cast<std::size_t>(skyFace[i]);
            g[i] += amplitude * valueNoise(memo[face][octave], scene.skyKeys[face][octave], s[i] * inverseCell, t[i] * inverseCell);
        }
    }
    for (int i = 0; i < n; ++i)
        row.grey[columns[i]] = cv::saturate_cast<std::uint8_t>(g[i]);
    if (row.disparity) {
        for (int i = 0; i < n; ++i) {
            row.disparity[columns[i]] = 0.0f;
            row.objectId[columns[i]] = kSkyId;
        }
    }
}

// Adds weight * valueNoise to g[i] for the floor's samples (s[i], t[i]) in metres, i < n. Where an
// octave's cells span many pixels of the row (runLength of them, about), in blocks that lie in one
// cell: along a row the floor's coordinates are monotone in u (each operation from the column's x
// to s keeps order, rounding too), so a block whose first and last samples lie in the cell lies in
// it all, and its interpolations need no test: a loop that vectorises. A block across a cell's
// edge, and a fine octave's samples, go one by one.
void addFloorOctave(std::uint64_t key, double weight, double inverse, double runLength, const double *s, const double *t,
                    double *g, int n)
{
    constexpr int kBlock = 8;
    constexpr std::uint64_t kOne = std::bit_cast<std::uint64_t>(1.0);
    NoiseCell cell;
    auto one = [&](int i) { g[i] += weight * valueNoise(cell, key, s[i] * inverse, t[i] * inverse); };
    if (runLength < 2 * kBlock) {
        for (int i = 0; i < n; ++i)
            one(i);
        return;
    }
    auto inCell = [&](int i) { // valueNoise's test
        const double ax = s[i] * inverse - cell.x0, ay = t[i] * inverse - cell.y0;
        return std::max(std::bit_cast<std::uint64_t>(ax), std::bit_cast<std::uint64_t>(ay)) < kOne;
    };
    int i = 0;
    for (; i + kBlock <= n; i += kBlock) {
        if (!(inCell(i) && inCell(i + kBlock - 1))) {
            for (int j = i; j < i + kBlock; ++j)
                one(j);
            continue;
        }
        const double x0 = cell.x0, y0 = cell.y0, v00 = cell.v00, dTop = cell.dTop, v01 = cell.v01, dBottom = cell.dBottom;
#pragma omp simd
        for (int j = i; j < i + kBlock; ++j) {
            const double ax = s[j] * inverse - x0, ay = t[j] * inverse - y0; // valueNoise's arithmetic
            const double top = v00 + ax * dTop, bottom = v01 + ax * dBottom;
            g[j] += weight * (top + ay * (bottom - top));
        }
    }
    for (; i < n; ++i)
        one(i);
}

void shadeFloor(const Row &row)
{
    const Rig &rig = *row.job->rig;
    const Scene &scene = *row.job->scene;
    const Vector3d &o = row.job->origin;
    RowScratch &r = *row.scratch;
    const int *const columns = r.floorColumns.data();
    const int n = r.floors;
    const double *const dx = r.dx.data(), *const dy = r.dy.data();
    double *const s = r.s.data(), *const t = r.t.data(), *const g = r.grey.data();
    const double z = row.floorDepth, ox = o.x(), oy = o.y();
    for (int i = 0; i < n; ++i) {
        s[i] = ox + z * dx[columns[i]]; // o + Z d, as Eigen computes it
        t[i] = oy + z * dy[columns[i]];
    }
    if (scene.floorTexture == SurfaceTexture::Noise) {
        std::fill(g, g + n, kNoiseMean);
        // The floor's shares are the row's: an octave is on or off for all of it.
        for (std::size_t k = 0; k < kOctaves; ++k) {
            if (!(row.floorShares[k] > 0.0))
                continue;
            // A row runs along the baseline: a cell spans cell / footprint pixels of it, fewer
            // where the row crosses the lattice aslant.
            const double runLength = kNoiseOctaves[k].cellM * row.floorInverseFootprint
                / (std::abs(rig.right.x()) + std::abs(rig.right.y()));
            addFloorOctave(scene.floorKeys[k], row.floorShares[k] * kNoiseOctaves[k].amplitude,
                           1.0 / kNoiseOctaves[k].cellM, runLength, s, t, g, n);
        }
    } else if (scene.floorTexture == SurfaceTexture::Checker) {
        for (int i = 0; i < n; ++i)
            g[i] = checkerGrey(s[i], t[i], row.floorInverseFootprint);
    } else {
        std::fill(g, g + n, kFloorPlainGrey);
    }
    const double floorShading = shading(Vector3d::UnitZ(), false);
    for (int i = 0; i < n; ++i)
        row.grey[columns[i]] = cv::saturate_cast<std::uint8_t>(g[i] * floorShading);
    if (row.disparity) {
        const auto floorDisparity = static_cast<float>(rig.fB * row.floorInverseDepth);
        for (int i = 0; i < n; ++i) {
            row.disparity[columns[i]] = floorDisparity;
            row.objectId[columns[i]] = kFloorId;
        }
    }
}

void shadeObjects(const Row &row)
{
    const Rig &rig = *row.job->rig;
    const std::vector<Shape> &shapes = row.job->scene->shapes;
    const Vector3d &o = row.job->origin;
    RowScratch &r = *row.scratch;
    const int *const columns = r.objectColumns.data();
    const int n = r.objects;
    double *const s = r.s.data(), *const t = r.t.data(), *const g = r.grey.data();
    double *const inverseDepth = r.inverseDepth.data(), *const inverseFootprint = r.inverseFootprint.data();
    int *const surface = r.surface.data();
    auto shapeOf = [&](int i) -> const Shape & {
        return shapes[static_cast<std::size_t>(surface[i] / FaceCount)];
    };

    // Whole-array arithmetic is Eigen's, two pixels per instruction: the same IEEE operations in
    // the same order as the scalar expressions in the comments (Vector3d's dot and norm sum
    // (x + y) + z).
    using Array = Eigen::Map<Eigen::ArrayXd>;
    Array dX(r.rayX.data(), n), dY(r.rayY.data(), n), dZ(r.rayZ.data(), n), z(r.hitDepth.data(), n);
    for (int i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(columns[i]);
        dX[i] = r.dx[u];
        dY[i] = r.dy[u];
        dZ[i] = r.dz[u];
        z[i] = r.depth[u];
        surface[i] = r.shape[u] * FaceCount + r.face[u];
    }
    Array inverseZ(inverseDepth, n);
    inverseZ = z.inverse(); // 1 / Z
    {
        // The hit point o + Z d, its texture coordinates and normal.
        Array pX(r.wx.data(), n), pY(r.wy.data(), n), pZ(r.wz.data(), n);
        pX = o.x() + z * dX;
        pY = o.y() + z * dY;
        pZ = o.z() + z * dZ;
        for (int i = 0; i < n; ++i) {
            const Surface hit = surfaceAt(shapeOf(i), surface[i] % FaceCount, Vector3d(pX[i], pY[i], pZ[i]));
            s[i] = hit.s;
            t[i] = hit.t;
            r.nx[static_cast<std::size_t>(i)] = hit.normal.x();
            r.ny[static_cast<std::size_t>(i)] = hit.normal.y();
            r.nz[static_cast<std::size_t>(i)] = hit.normal.z();
            r.twoSided[static_cast<std::size_t>(i)] = hit.twoSided;
        }
    }
    const Array nX(r.nx.data(), n), nY(r.ny.data(), n), nZ(r.nz.data(), n);
    {
        // The footprint of a pixel along the baseline as the left camera sees p, so that both views
        // give p the same grey: (Z / f) |r - w (n.r) / (n.w)|, w = (p - left origin) / Z; 0 where
        // |n.w| <= 1e-9 (seen edge on). Plain surfaces ignore it.
        const Vector3d offset = o - rig.leftOrigin;
        const Vector3d &right = rig.right;
        Array wX(r.wx.data(), n), wY(r.wy.data(), n), wZ(r.wz.data(), n), nw(r.nw.data(), n); // p's room
        wX = dX + offset.x() * inverseZ; // w = d + offset / Z
        wY = dY + offset.y() * inverseZ;
        wZ = dZ + offset.z() * inverseZ;
        nw = nX * wX + nY * wY + nZ * wZ; // n.w
        Array along(r.along.data(), n);
        along = (nX * right.x() + nY * right.y() + nZ * right.z()) / nw; // (n.r) / (n.w)
        // |r - w along|, the footprint's stretch.
        wX = right.x() - wX * along;
        wY = right.y() - wY * along;
        wZ = right.z() - wZ * along;
        Array(inverseFootprint, n) =
            (nw.abs() > 1e-9).select((rig.f * inverseZ) / (wX * wX + wY * wY + wZ * wZ).sqrt(), 0.0);
    }
    // The greys: noise one octave after the other (each surface's memo starting afresh where the
    // surface changes), checker and plain directly.
    const SurfaceKeys **const noiseKeys = r.noiseKeys.data(); // null: not noise
    for (int i = 0; i < n; ++i) {
        const Shape &shape = shapeOf(i);
        noiseKeys[i] = nullptr;
        switch (shape.texture) {
        case SurfaceTexture::Noise:
            g[i] = kNoiseMean;
            noiseKeys[i] = &shape.keys[static_cast<std::size_t>(surface[i] % FaceCount)];
            break;
        case SurfaceTexture::Checker: g[i] = checkerGrey(s[i], t[i], inverseFootprint[i]); break;
        case SurfaceTexture::Plain: g[i] = shape.plainGrey; break;
        }
    }
    for (std::size_t k = 0; k < kOctaves; ++k) {
        const double inverse = 1.0 / kNoiseOctaves[k].cellM;
        NoiseCell cell;
        int cellSurface = -1;
        for (int i = 0; i < n; ++i) {
            if (!noiseKeys[i])
                continue;
            const double share = survivingShare(kNoiseOctaves[k].cellM * inverseFootprint[i]);
            if (!(share > 0.0))
                continue;
            const std::uint64_t key = (*noiseKeys[i])[k];
            if (surface[i] != cellSurface) {
                cell = NoiseCell{};
                cellSurface = surface[i];
            }
            g[i] += share * kNoiseOctaves[k].amplitude * valueNoise(cell, key, s[i] * inverse, t[i] * inverse);
        }
    }
    for (int i = 0; i < n; ++i) {
        const int u = columns[i];
        const auto at = static_cast<std::size_t>(i);
        row.grey[u] = cv::saturate_cast<std::uint8_t>(
            g[i] * shading(Vector3d(nX[i], nY[i], nZ[i]), r.twoSided[at] != 0));
    }
    if (row.disparity) {
        for (int i = 0; i < n; ++i) {
            row.disparity[columns[i]] = static_cast<float>(rig.fB * inverseDepth[i]);
            row.objectId[columns[i]] = shapeOf(i).id;
        }
    }
}

void renderRow(const ViewJob &job, int v, RowScratch &scratch)
{
    const Rig &rig = *job.rig;
    const Vector3d &o = job.origin;
    Row row;
    row.job = &job;
    row.scratch = &scratch;
    row.base = rig.forward + ((v + 0.5 - rig.height / 2.0) / rig.f) * rig.down;
    row.band = v / job.culling->bandRows;

    // The camera has no roll, so its x axis is level: every ray of a row has the same z and meets
    // the floor at the same depth, where a pixel covers Z / f along the baseline.
    row.floorDepth = row.base.z() < 0.0 ? -o.z() / row.base.z() : kInfinity;
    if (!(row.floorDepth <= kMaxSurfaceDepthM))
        row.floorDepth = kInfinity;
    row.floorInverseDepth = 1.0 / row.floorDepth;
    row.floorInverseFootprint = rig.f * row.floorInverseDepth;
    row.floorShares = octaveShares(row.floorInverseFootprint);

    scratch.resize(static_cast<std::size_t>(rig.width));
    findHits(row);

    // Which pixels see the sky, the floor, an object: every column is written to all three lists,
    // and only the list it belongs to moves on (no branch to mispredict where the surface changes).
    {
        int *const sky = scratch.skyColumns.data(), *const floor = scratch.floorColumns.data();
        int *const object = scratch.objectColumns.data();
        const double *const depth = scratch.depth.data();
        const int *const shape = scratch.shape.data();
        int skies = 0, floors = 0, objects = 0;
        for (int u = 0; u < rig.width; ++u) {
            const bool isSky = depth[u] == kInfinity, isObject = shape[u] >= 0;
            sky[skies] = u;
            floor[floors] = u;
            object[objects] = u;
            skies += isSky;
            floors += !isSky && !isObject;
            objects += isObject;
        }
        scratch.skies = skies;
        scratch.floors = floors;
        scratch.objects = objects;
    }

    row.grey = job.grey->ptr<std::uint8_t>(v);
    row.disparity = job.disparity ? job.disparity->ptr<float>(v) : nullptr;
    row.objectId = job.objectId ? job.objectId->ptr<int>(v) : nullptr;
    shadeSky(row);
    shadeFloor(row);
    shadeObjects(row);
}

} // namespace

// Frames handed out before, kept to be rendered into again once nobody else holds their images.
struct CourseRenderer::FramePool {
    static constexpr std::size_t kFrames = 4; // a frame in use downstream, one being rendered, spares
    std::mutex mutex;
    std::vector<RenderedFrame> frames;
    std::shared_ptr<const Scene> prepared; // the course's scene, made by the first render

    std::shared_ptr<const Scene> scene(const Course &course)
    {
        const std::lock_guard lock(mutex);
        if (!prepared)
            prepared = std::make_shared<const Scene>(makeScene(course));
        return prepared;
    }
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
    const std::shared_ptr<const Scene> scene = m_pool ? m_pool->scene(m_course) : std::make_shared<const Scene>(makeScene(m_course));
    const double pitch = m_course.camera.pitchDeg;
    // Kept by the renders on this thread, as the workers keep their RowScratch: no heap traffic
    // per frame (freeing and growing the heap again costs page faults and, on a virtual machine,
    // a flush of every core's TLB). Named through references: a lambda running on a worker
    // thread would name that thread's own.
    thread_local Culling leftStore, rightStore;
    Culling &leftCulling = leftStore, &rightCulling = rightStore;
    prepareCulling(leftCulling, rig, pitch, rig.leftOrigin, scene->shapes, m_course.objects);
    prepareCulling(rightCulling, rig, pitch, rig.rightOrigin, scene->shapes, m_course.objects);
    // The bands in parallel too: their bearings (two atan2 per column) were most of a render's
    // serial work.
    const int bands = static_cast<int>(leftCulling.bands.size());
    cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range &range) {
        for (int band = range.start; band < range.end; ++band)
            cullBand(band, rig, pitch, {&leftCulling, &rightCulling});
    });

    frame.left.create(rig.height, rig.width, CV_8UC1);
    frame.right.create(rig.height, rig.width, CV_8UC1);
    frame.disparity.create(rig.height, rig.width, CV_32FC1);
    frame.objectId.create(rig.height, rig.width, CV_32SC1);

    const ViewJob left{&rig, scene.get(), &leftCulling, rig.leftOrigin, &frame.left, &frame.disparity, &frame.objectId};
    const ViewJob right{&rig, scene.get(), &rightCulling, rig.rightOrigin, &frame.right, nullptr, nullptr};
    // Rows of both views in one loop; each pixel is computed on its own, so the split does not
    // change a byte.
    const int rows = rig.height;
    cv::parallel_for_(
        cv::Range(0, 2 * rows),
        [&](const cv::Range &range) {
            thread_local RowScratch scratch; // kept by each worker from row to row and frame to frame
            for (int r = range.start; r < range.end; ++r)
                renderRow(r < rows ? left : right, r < rows ? r : r - rows, scratch);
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
