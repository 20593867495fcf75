#include "core/TriclopsCalibration.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

namespace stereoavoid {

namespace {

using Tokens = std::vector<std::string>;

Tokens split(const std::string &line)
{
    Tokens tokens;
    std::istringstream in(line);
    std::string t;
    while (in >> t)
        tokens.push_back(t);
    return tokens;
}

std::string joined(const Tokens &tokens, std::size_t from)
{
    std::string out;
    for (std::size_t i = from; i < tokens.size(); ++i)
        out += (out.empty() ? "" : " ") + tokens[i];
    return out;
}

bool parseDouble(const std::string &text, double &value)
{
    // from_chars never reads a locale's decimal comma, which a camera's text never has.
    const char *end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool parseInteger(const std::string &text, long long &value)
{
    const char *end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end;
}

// Reads the text line by line, keeping the line number for messages.
class Parser
{
public:
    Parser(const std::string &text, std::string name) : m_name(std::move(name)) { m_in.str(text); }

    std::expected<TriclopsCalibration, std::string> parse();

private:
    enum class Block { None, Camera, Warp, Coefficients };

    std::unexpected<std::string> failHere(const std::string &what) const
    {
        return std::unexpected(m_name + ":" + std::to_string(m_line) + ": " + what);
    }

    // The values after the keyword as numbers, exactly `count` of them (any number when count < 0).
    std::expected<std::vector<double>, std::string> numbers(const Tokens &t, int count) const
    {
        const std::size_t given = t.size() - 1;
        if (count >= 0 && given != static_cast<std::size_t>(count))
            return failHere(t[0] + " needs " + std::to_string(count) + (count == 1 ? " value" : " values") + ", not "
                            + std::to_string(given) + (given ? " (\"" + joined(t, 1) + "\")" : ""));
        std::vector<double> out;
        for (std::size_t i = 1; i < t.size(); ++i) {
            double v = 0.0;
            if (!parseDouble(t[i], v))
                return failHere(t[0] + ": \"" + t[i] + "\" is not a number");
            out.push_back(v);
        }
        return out;
    }

    std::expected<std::vector<int>, std::string> integers(const Tokens &t, int count) const
    {
        const std::size_t given = t.size() - 1;
        if (given != static_cast<std::size_t>(count))
            return failHere(t[0] + " needs " + std::to_string(count) + (count == 1 ? " whole number" : " whole numbers")
                            + ", not " + std::to_string(given) + (given ? " (\"" + joined(t, 1) + "\")" : ""));
        std::vector<int> out;
        for (std::size_t i = 1; i < t.size(); ++i) {
            long long v = 0;
            if (!parseInteger(t[i], v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
                return failHere(t[0] + ": \"" + t[i] + "\" is not a whole number");
            out.push_back(static_cast<int>(v));
        }
        return out;
    }

    std::expected<bool, std::string> onOff(const Tokens &t) const
    {
        if (t.size() == 2 && (t[1] == "on" || t[1] == "off"))
            return t[1] == "on";
        return failHere(t[0] + " must be on or off, not \"" + joined(t, 1) + "\"");
    }

    std::expected<void, std::string> topLevel(const Tokens &t, TriclopsCalibration &c);
    std::expected<void, std::string> cameraLine(const Tokens &t, TriclopsCamera &camera);
    std::expected<void, std::string> warpLine(const Tokens &t, TriclopsWarp &warp);
    // A line of coefficients, or the EndWarp that checks them.
    std::expected<void, std::string> coefficientLine(const Tokens &t, TriclopsWarp &warp, int blockLine);

    std::string m_name;
    std::istringstream m_in;
    int m_line = 0;
    std::set<std::string> m_seen; // the top-level fields read
    int m_knots = -1;             // NumberKnots of the warp being read
};

std::expected<void, std::string> Parser::topLevel(const Tokens &t, TriclopsCalibration &c)
{
    const std::string &key = t[0];
    const auto setInts = [&](int count, const std::function<void(const std::vector<int> &)> &set) -> std::expected<void, std::string> {
        auto v = integers(t, count);
        if (!v)
            return std::unexpected(v.error());
        set(*v);
        return {};
    };
    const auto setNumbers = [&](int count, const std::function<void(const std::vector<double> &)> &set) -> std::expected<void, std::string> {
        auto v = numbers(t, count);
        if (!v)
            return std::unexpected(v.error());
        set(*v);
        return {};
    };
    const auto setFlag = [&](bool &flag) -> std::expected<void, std::string> {
        auto v = onOff(t);
        if (!v)
            return std::unexpected(v.error());
        flag = *v;
        return {};
    };
    TriclopsStereoSettings &s = c.stereo;

    std::expected<void, std::string> done;
    if (key == "Version") {
        std::string v = joined(t, 1);
        v.erase(std::remove(v.begin(), v.end(), '"'), v.end());
        c.version = v;
    } else if (key == "BuildNumber") {
        done = setInts(1, [&](const auto &v) { c.buildNumber = v[0]; });
    } else if (key == "Product") {
        c.product = joined(t, 1);
    } else if (key == "SerialNumber") {
        long long v = 0;
        if (t.size() != 2 || !parseInteger(t[1], v) || v < 0 || v > 4294967295LL)
            return failHere("SerialNumber must be one whole number, not \"" + joined(t, 1) + "\"");
        c.serialNumber = static_cast<std::uint32_t>(v);
    } else if (key == "PartID") {
        c.partId = joined(t, 1);
    } else if (key == "Date") {
        c.date = joined(t, 1);
    } else if (key == "SensorResolution") {
        done = setInts(2, [&](const auto &v) { c.sensorResolution = {v[0], v[1]}; }); // columns rows
    } else if (key == "Resolution") {
        done = setInts(2, [&](const auto &v) { s.resolution = {v[1], v[0]}; }); // rows columns
    } else if (key == "Disparity") {
        done = setInts(2, [&](const auto &v) {
            s.minDisparity = v[0];
            s.maxDisparity = v[1];
        });
    } else if (key == "StereoMaskSize") {
        done = setInts(1, [&](const auto &v) { s.stereoMaskSize = v[0]; });
    } else if (key == "EdgeMaskSize") {
        done = setInts(1, [&](const auto &v) { s.edgeMaskSize = v[0]; });
    } else if (key == "EdgeCorrelation") {
        done = setFlag(s.edgeCorrelation);
    } else if (key == "LowPass") {
        done = setFlag(s.lowPass);
    } else if (key == "Rectify") {
        done = setFlag(s.rectify);
    } else if (key == "DoStereo") {
        done = setFlag(s.doStereo);
    } else if (key == "SubPixelInterpolate") {
        done = setFlag(s.subpixel);
    } else if (key == "TextureValidation") {
        done = setFlag(s.textureValidation);
    } else if (key == "TextureValidationThreshold") {
        done = setNumbers(1, [&](const auto &v) { s.textureThreshold = v[0]; });
    } else if (key == "TextureValidationMapping") {
        done = setInts(1, [&](const auto &v) { s.textureMapping = v[0]; });
    } else if (key == "UniqueValidation") {
        done = setFlag(s.uniqueValidation);
    } else if (key == "UniqueValidationThreshold") {
        done = setNumbers(1, [&](const auto &v) { s.uniqueThreshold = v[0]; });
    } else if (key == "UniqueValidationMapping") {
        done = setInts(1, [&](const auto &v) { s.uniqueMapping = v[0]; });
    } else if (key == "SurfaceValidation") {
        done = setFlag(s.surfaceValidation);
    } else if (key == "SurfaceValidationMapping") {
        done = setInts(1, [&](const auto &v) { s.surfaceMapping = v[0]; });
    } else if (key == "SurfaceValidationDifference") {
        done = setNumbers(1, [&](const auto &v) { s.surfaceDifference = v[0]; });
    } else if (key == "SurfaceValidationSize") {
        done = setInts(1, [&](const auto &v) { s.surfaceSize = v[0]; });
    } else if (key == "CameraConfiguration") {
        c.cameraConfiguration = joined(t, 1);
    } else if (key == "FocalLength") {
        done = setNumbers(2, [&](const auto &v) {
            c.focalLengthX = v[0];
            c.focalLengthY = v[1];
        });
    } else if (key == "ImageCenter") {
        done = setNumbers(2, [&](const auto &v) { c.imageCentre = {v[0], v[1]}; });
    } else if (key == "BaseLine") {
        done = setNumbers(1, [&](const auto &v) { c.baselineMetres = v[0]; });
    } else {
        // Fields we do not use (Debug, DisparityMapping, ShearAngle, SkewingMatrix, ...) and
        // those of later versions are passed over.
        return {};
    }
    if (done)
        m_seen.insert(key);
    return done;
}

std::expected<void, std::string> Parser::cameraLine(const Tokens &t, TriclopsCamera &camera)
{
    const std::string &key = t[0];
    if (key == "Id") {
        auto v = integers(t, 1);
        if (!v)
            return std::unexpected(v.error());
        camera.id = (*v)[0];
    } else if (key == "Channel") {
        camera.channel = joined(t, 1);
    } else if (key == "Position") {
        auto v = numbers(t, 3);
        if (!v)
            return std::unexpected(v.error());
        camera.position = {(*v)[0], (*v)[1], (*v)[2]};
    } else if (key == "Gain") {
        auto v = numbers(t, 1);
        if (!v)
            return std::unexpected(v.error());
        camera.gain = (*v)[0];
    } else if (key == "Warp" || key == "IWarp") {
        auto v = integers(t, 2);
        if (!v)
            return std::unexpected(v.error());
        (key == "Warp" ? camera.warpX : camera.inverseWarpX) = (*v)[0];
        (key == "Warp" ? camera.warpY : camera.inverseWarpY) = (*v)[1];
    }
    return {};
}

std::expected<void, std::string> Parser::warpLine(const Tokens &t, TriclopsWarp &warp)
{
    const std::string &key = t[0];
    if (key == "Id") {
        auto v = integers(t, 1);
        if (!v)
            return std::unexpected(v.error());
        warp.id = (*v)[0];
    } else if (key == "NumberKnots") {
        auto v = integers(t, 1);
        if (!v)
            return std::unexpected(v.error());
        m_knots = (*v)[0];
    } else if (key == "KnotsX" || key == "KnotsY") {
        auto v = numbers(t, m_knots);
        if (!v)
            return std::unexpected(v.error());
        (key == "KnotsX" ? warp.knotsX : warp.knotsY) = *v;
    } else if (key == "NumberCoefs") {
        auto v = integers(t, 2);
        if (!v)
            return std::unexpected(v.error());
        warp.coefficientsX = (*v)[0];
        warp.coefficientsY = (*v)[1];
    }
    return {};
}

std::expected<void, std::string> Parser::coefficientLine(const Tokens &t, TriclopsWarp &warp, int blockLine)
{
    if (t[0] == "EndWarp") {
        const std::size_t expected = static_cast<std::size_t>(std::max(0, warp.coefficientsX))
            * static_cast<std::size_t>(std::max(0, warp.coefficientsY));
        if (warp.id < 0)
            return failHere("the warp that begins on line " + std::to_string(blockLine) + " has no Id");
        if (warp.coefficients.size() != expected || expected == 0)
            return failHere("warp " + std::to_string(warp.id) + " has " + std::to_string(warp.coefficients.size())
                            + " coefficients, NumberCoefs says " + std::to_string(warp.coefficientsX) + "x"
                            + std::to_string(warp.coefficientsY));
        if (warp.knotsX.empty() || warp.knotsY.empty())
            return failHere("warp " + std::to_string(warp.id) + " has no KnotsX or KnotsY");
        return {};
    }
    for (const std::string &token : t) {
        double v = 0.0;
        if (!parseDouble(token, v))
            return failHere("a coefficient of warp " + std::to_string(warp.id) + ", \"" + token + "\", is not a number");
        warp.coefficients.push_back(v);
    }
    return {};
}

std::expected<TriclopsCalibration, std::string> Parser::parse()
{
    TriclopsCalibration c;
    c.source = m_name;
    Block block = Block::None;
    TriclopsCamera camera;
    TriclopsWarp warp;
    int blockLine = 0;
    std::string comment;
    std::string line;
    while (std::getline(m_in, line)) {
        ++m_line;
        // The camera's memory is read in whole quadlets: the text may end in NULs; a copy made on
        // Windows ends its lines in CR.
        line.erase(std::remove_if(line.begin(), line.end(), [](char ch) { return ch == '\r' || ch == '\0'; }),
                   line.end());
        const Tokens t = split(line);
        if (t.empty())
            continue;
        if (t[0][0] == '#') {
            comment = joined(t, 0).substr(1);
            comment.erase(0, comment.find_first_not_of(' '));
            continue;
        }
        switch (block) {
        case Block::None:
            if (t[0] == "BeginCamera") {
                block = Block::Camera;
                blockLine = m_line;
                camera = {};
            } else if (t[0] == "BeginWarp") {
                block = Block::Warp;
                blockLine = m_line;
                warp = {};
                warp.description = comment;
                m_knots = -1;
            } else if (auto ok = topLevel(t, c); !ok) {
                return std::unexpected(ok.error());
            }
            break;
        case Block::Camera:
            if (t[0] == "BeginCamera" || t[0] == "BeginWarp")
                return failHere(t[0] + " inside the camera that begins on line " + std::to_string(blockLine)
                                + ": BeginCamera without EndCamera");
            if (t[0] == "EndCamera") {
                if (camera.id < 0)
                    return failHere("the camera that begins on line " + std::to_string(blockLine) + " has no Id");
                c.cameras.push_back(camera);
                block = Block::None;
            } else if (auto ok = cameraLine(t, camera); !ok) {
                return std::unexpected(ok.error());
            }
            break;
        case Block::Warp:
        case Block::Coefficients:
            if (t[0] == "BeginCamera" || t[0] == "BeginWarp")
                return failHere(t[0] + " inside the warp that begins on line " + std::to_string(blockLine)
                                + ": BeginWarp without EndWarp");
            if (block == Block::Coefficients) {
                if (auto ok = coefficientLine(t, warp, blockLine); !ok)
                    return std::unexpected(ok.error());
                if (t[0] == "EndWarp") {
                    c.warps.push_back(std::move(warp));
                    warp = {};
                    block = Block::None;
                }
                break;
            }
            if (t[0] == "Coefs") {
                block = Block::Coefficients;
                break;
            }
            if (t[0] == "EndWarp")
                return failHere("the warp that begins on line " + std::to_string(blockLine) + " has no Coefs");
            if (auto ok = warpLine(t, warp); !ok)
                return std::unexpected(ok.error());
            break;
        }
        comment.clear();
    }
    if (block != Block::None)
        return std::unexpected(m_name + ":" + std::to_string(blockLine) + ": "
                               + (block == Block::Camera ? "BeginCamera without EndCamera" : "BeginWarp without EndWarp"));

    if (m_seen.empty())
        return std::unexpected(m_name + ": not a Triclops calibration file (none of its fields, such as Version, "
                                        "FocalLength or BaseLine, is there)");
    const std::pair<const char *, const char *> required[] = {
        {"SensorResolution", "the sensor's image size"},
        {"FocalLength", "the normalised focal length"},
        {"ImageCenter", "the normalised image centre"},
        {"BaseLine", "the baseline in metres"},
        {"Resolution", "the processing resolution"},
        {"Disparity", "the disparity range"},
        {"StereoMaskSize", "the correlation mask size"},
    };
    for (const auto &[field, what] : required) {
        if (!m_seen.count(field))
            return std::unexpected(m_name + ": the field " + field + " (" + what + ") is missing");
    }
    if (c.cameraConfiguration.empty())
        return std::unexpected(m_name + ": the field CameraConfiguration is missing");
    if (c.sensorResolution.width <= 0 || c.sensorResolution.height <= 0)
        return std::unexpected(m_name + ": SensorResolution must be positive");
    if (c.stereo.resolution.width <= 0 || c.stereo.resolution.height <= 0)
        return std::unexpected(m_name + ": Resolution must be positive");
    if (!(c.focalLengthX > 0.0) || !(c.focalLengthY > 0.0))
        return std::unexpected(m_name + ": FocalLength must be positive");
    if (!(c.baselineMetres > 0.0))
        return std::unexpected(m_name + ": BaseLine must be positive");
    if (c.stereo.maxDisparity < c.stereo.minDisparity || c.stereo.minDisparity < 0)
        return std::unexpected(m_name + ": Disparity " + std::to_string(c.stereo.minDisparity) + " "
                               + std::to_string(c.stereo.maxDisparity) + " is not a range");
    if (c.stereo.stereoMaskSize <= 0)
        return std::unexpected(m_name + ": StereoMaskSize must be positive");
    return c;
}

int roundUpTo16(int n)
{
    return std::max(16, (n + 15) / 16 * 16);
}

int oddWithin(int n, int low, int high)
{
    if (n % 2 == 0)
        ++n;
    return std::clamp(n, low, high);
}

} // namespace

const TriclopsCamera *TriclopsCalibration::rightCamera() const
{
    for (const TriclopsCamera &camera : cameras) {
        if (camera.position.isZero())
            return &camera;
    }
    return nullptr;
}

const TriclopsCamera *TriclopsCalibration::leftCamera() const
{
    for (const TriclopsCamera &camera : cameras) {
        if (camera.position.x() < 0.0 && camera.position.y() == 0.0)
            return &camera;
    }
    return nullptr;
}

const TriclopsWarp *TriclopsCalibration::warp(int id) const
{
    for (const TriclopsWarp &w : warps) {
        if (w.id == id)
            return &w;
    }
    return nullptr;
}

std::expected<TriclopsCalibration, std::string> parseTriclopsCalibration(const std::string &text, const std::string &name)
{
    return Parser(text, name).parse();
}

std::expected<TriclopsCalibration, std::string> readTriclopsCalibration(const std::string &path)
{
    std::ifstream file(path, std::ios::binary);
    if (!file)
        return std::unexpected(path + ": cannot be opened (missing or unreadable)");
    std::ostringstream text;
    text << file.rdbuf();
    if (file.bad())
        return std::unexpected(path + ": cannot be read");
    if (text.str().empty())
        return std::unexpected(path + ": is empty, not a Triclops calibration file");
    return parseTriclopsCalibration(text.str(), path);
}

Settings triclopsProfile(const TriclopsCalibration &calibration, const Settings &base, int frameWidth)
{
    Settings s = base;
    const TriclopsStereoSettings &t = calibration.stereo;
    const double scale = frameWidth > 0 && t.resolution.width > 0 ? double(frameWidth) / t.resolution.width : 1.0;
    const auto scaled = [scale](int v) { return static_cast<int>(std::lround(v * scale)); };

    MatcherParameters &m = s.matcher;
    if (m.kind != MatcherKind::BlockMatching) {
        // Triclops correlates with the sum of absolute differences over a window: block matching.
        const SearchRange keepRange = m.range;
        m = MatcherParameters::defaultsFor(MatcherKind::BlockMatching);
        m.range = keepRange;
    }
    m.range.minDisparity = scaled(t.minDisparity);
    // Triclops searches min..max inclusive: our range must reach max, so min + num - 1 >= max.
    m.range.numDisparities = roundUpTo16(scaled(t.maxDisparity) - m.range.minDisparity + 1);
    m.blockSize = oddWithin(scaled(t.stereoMaskSize), 5, 255);
    m.preFilterType = t.edgeCorrelation ? PreFilter::XSobel : PreFilter::NormalizedResponse;
    if (t.edgeMaskSize > 0)
        m.preFilterSize = oddWithin(scaled(t.edgeMaskSize), 5, 255);
    return s;
}

std::expected<StereoCalibration, std::string> triclopsRectifiedGeometry(const TriclopsCalibration &calibration,
                                                                        ImageSize frames)
{
    const std::string &name = calibration.source;
    if (calibration.cameraConfiguration != "2CameraHorizontal")
        return std::unexpected(name + ": the camera configuration is " + calibration.cameraConfiguration
                               + ", not a horizontal pair (2CameraHorizontal)");
    if (frames.width <= 0 || frames.height <= 0)
        return std::unexpected(name + ": no image size to scale the geometry to");
    const double fx = calibration.focalLengthX * frames.width;
    const double fy = calibration.focalLengthY * frames.height;
    // The normalisation is per axis: frames of another aspect ratio than the sensor's would get
    // pixels that are not square, which no Triclops rectification produces.
    if (std::abs(fx - fy) > 0.01 * fx)
        return std::unexpected(name + ": the geometry is for the " + std::to_string(calibration.sensorResolution.width)
                               + "x" + std::to_string(calibration.sensorResolution.height)
                               + " sensor's aspect ratio, not for " + std::to_string(frames.width) + "x"
                               + std::to_string(frames.height) + " images");
    const Eigen::Vector2d c = calibration.imageCentrePixels(frames);
    const double b = calibration.baselineMetres;

    StereoCalibration s;
    s.imageSize = frames;
    s.K1 << fx, 0.0, c.x(), 0.0, fy, c.y(), 0.0, 0.0, 1.0;
    s.K2 = s.K1;
    s.D1.resize(0);
    s.D2.resize(0);
    s.R.setIdentity();
    s.T = Eigen::Vector3d(-b, 0.0, 0.0);
    s.R1.setIdentity();
    s.R2.setIdentity();
    s.P1.setZero();
    s.P1.leftCols<3>() = s.K1;
    s.P2 = s.P1;
    s.P2(0, 3) = -fx * b;
    // OpenCV's stereoRectify Q for equal principal points: Z = f B / d.
    s.Q.setZero();
    s.Q(0, 0) = 1.0;
    s.Q(0, 3) = -c.x();
    s.Q(1, 1) = 1.0;
    s.Q(1, 3) = -c.y();
    s.Q(2, 3) = fx;
    s.Q(3, 2) = 1.0 / b;
    s.source = name + " (for depth and T in metres of already-rectified Triclops images)";
    return s;
}

// ---- The B-spline warps ----------------------------------------------------------------------

namespace {

constexpr double kKnotTolerance = 1e-6; // the file writes knots with 6 digits

std::string sizeText(ImageSize size)
{
    return std::to_string(size.width) + "x" + std::to_string(size.height);
}

std::string warpName(const TriclopsWarp &warp)
{
    return "warp " + std::to_string(warp.id) + (warp.description.empty() ? "" : " (" + warp.description + ")");
}

std::string cameraName(const TriclopsCalibration &calibration, const TriclopsCamera &camera)
{
    const char *side = &camera == calibration.rightCamera() ? " (right)"
        : &camera == calibration.leftCamera()               ? " (left)"
                                                            : "";
    return "camera " + std::to_string(camera.id) + side;
}

std::expected<void, std::string> checkKnots(const std::vector<double> &knots, int coefficients, const char *axis,
                                            const std::string &where)
{
    const std::size_t expected = static_cast<std::size_t>(coefficients) + 4;
    if (knots.size() != expected)
        return std::unexpected(where + ": " + std::to_string(knots.size()) + " knots in Knots" + axis + ", "
                               + std::to_string(coefficients) + " coefficients need " + std::to_string(expected)
                               + " (a cubic B-spline has coefficients + 4 knots)");
    if (!std::is_sorted(knots.begin(), knots.end()))
        return std::unexpected(where + ": the knots in Knots" + axis + " decrease");
    // Clamped over the normalised image: four knots at 0 and four at 1, so that the surface
    // reaches the image's edges with its outer coefficients.
    for (int k = 0; k < 4; ++k) {
        if (std::abs(knots[std::size_t(k)]) > kKnotTolerance || std::abs(knots[expected - 1 - std::size_t(k)] - 1.0) > kKnotTolerance)
            return std::unexpected(where + ": Knots" + axis + " is not clamped over 0..1 (four knots at 0 and four at 1)");
    }
    return {};
}

// The weights at the pixel centres of a row or column of `pixels`.
std::vector<CubicSplineWeights> weightsAtPixels(const std::vector<double> &knots, int pixels)
{
    std::vector<CubicSplineWeights> out(static_cast<std::size_t>(pixels));
    for (int p = 0; p < pixels; ++p)
        out[std::size_t(p)] = cubicSplineWeights(knots, (p + 0.5) / pixels);
    return out;
}

// A warp prepared for a whole image: the basis weights of every column and row, computed once.
// A row's coefficients are first combined over y (coefficientsX values), leaving four
// multiply-adds a pixel.
class WarpSampler
{
public:
    WarpSampler(const TriclopsWarp &warp, ImageSize size)
        : m_warp(warp)
        , m_columns(weightsAtPixels(warp.knotsX, size.width))
        , m_rows(weightsAtPixels(warp.knotsY, size.height))
        , m_rowValues(static_cast<std::size_t>(warp.coefficientsX))
    {
    }

    void startRow(int y)
    {
        const CubicSplineWeights &w = m_rows[std::size_t(y)];
        const std::size_t ny = static_cast<std::size_t>(m_warp.coefficientsY);
        for (std::size_t i = 0; i < m_rowValues.size(); ++i) {
            const double *c = m_warp.coefficients.data() + i * ny + std::size_t(w.first);
            m_rowValues[i] = w.weights[0] * c[0] + w.weights[1] * c[1] + w.weights[2] * c[2] + w.weights[3] * c[3];
        }
    }

    double at(int x) const
    {
        const CubicSplineWeights &w = m_columns[std::size_t(x)];
        const double *r = m_rowValues.data() + w.first;
        return w.weights[0] * r[0] + w.weights[1] * r[1] + w.weights[2] * r[2] + w.weights[3] * r[3];
    }

private:
    const TriclopsWarp &m_warp;
    std::vector<CubicSplineWeights> m_columns;
    std::vector<CubicSplineWeights> m_rows;
    std::vector<double> m_rowValues;
};

// The X and Y warps of a camera in one direction, checked.
std::expected<std::pair<const TriclopsWarp *, const TriclopsWarp *>, std::string>
cameraWarps(const TriclopsCalibration &calibration, const TriclopsCamera &camera, TriclopsWarpDirection direction)
{
    const bool forward = direction == TriclopsWarpDirection::RectifiedToRaw;
    const int ids[2] = {forward ? camera.warpX : camera.inverseWarpX, forward ? camera.warpY : camera.inverseWarpY};
    const TriclopsWarp *warps[2] = {nullptr, nullptr};
    for (int axis = 0; axis < 2; ++axis) {
        const std::string what = std::string(forward ? "forward " : "inverse ") + (axis == 0 ? "X" : "Y") + " warp";
        if (ids[axis] < 0)
            return std::unexpected(calibration.source + ": " + cameraName(calibration, camera) + " has no " + what + " ("
                                   + (forward ? "Warp" : "IWarp") + " x y)");
        warps[axis] = calibration.warp(ids[axis]);
        if (!warps[axis])
            return std::unexpected(calibration.source + ": " + cameraName(calibration, camera) + " names " + what + " "
                                   + std::to_string(ids[axis]) + ", which the file does not hold");
        if (auto ok = checkTriclopsWarp(*warps[axis], calibration.source); !ok)
            return std::unexpected(ok.error());
    }
    return std::pair{warps[0], warps[1]};
}

// Point Grey's warps as the rectification of a StereoCalibration: the forward maps of the
// left and right cameras.
class TriclopsRectification final : public RectificationWarp
{
public:
    TriclopsRectification(TriclopsCalibration calibration, std::string fileText)
        : m_calibration(std::move(calibration))
        , m_fileText(std::move(fileText))
    {
    }

    std::expected<RectificationMaps, std::string> maps(Camera camera, ImageSize size) const override
    {
        const TriclopsCamera *c = camera == Camera::Left ? m_calibration.leftCamera() : m_calibration.rightCamera();
        if (!c)
            return std::unexpected(m_calibration.source + ": no " + (camera == Camera::Left ? "left" : "right") + " camera");
        return triclopsWarpMaps(m_calibration, *c, size, TriclopsWarpDirection::RectifiedToRaw);
    }

    const std::string &fileText() const override { return m_fileText; }

private:
    const TriclopsCalibration m_calibration;
    const std::string m_fileText;
};

} // namespace

CubicSplineWeights cubicSplineWeights(const std::vector<double> &knots, double u)
{
    CubicSplineWeights out;
    const int n = static_cast<int>(knots.size()) - 4; // the number of basis functions
    if (n < 4)
        return out;
    const double low = knots[3], high = knots[std::size_t(n)];
    u = u > low ? std::min(u, high) : low; // NaN too: never a span outside the knots
    // The span k with knots[k] <= u < knots[k + 1], 3 <= k <= n - 1; at the domain's end the last
    // non-empty span, whose last function is 1 there.
    int k = 0;
    if (u >= high) {
        k = n - 1;
        while (k > 3 && !(knots[std::size_t(k)] < knots[std::size_t(k) + 1]))
            --k;
    } else {
        k = static_cast<int>(std::upper_bound(knots.begin() + 3, knots.begin() + n + 1, u) - knots.begin()) - 1;
    }
    // Cox-de Boor, raised from degree 0 to 3 in place (The NURBS Book, A2.2).
    std::array<double, 4> &N = out.weights;
    std::array<double, 4> left{}, right{};
    N[0] = 1.0;
    for (int j = 1; j <= 3; ++j) {
        left[std::size_t(j)] = u - knots[std::size_t(k + 1 - j)];
        right[std::size_t(j)] = knots[std::size_t(k + j)] - u;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            const double span = right[std::size_t(r + 1)] + left[std::size_t(j - r)];
            const double t = span > 0.0 ? N[std::size_t(r)] / span : 0.0;
            N[std::size_t(r)] = saved + right[std::size_t(r + 1)] * t;
            saved = left[std::size_t(j - r)] * t;
        }
        N[std::size_t(j)] = saved;
    }
    out.first = k - 3;
    return out;
}

std::expected<void, std::string> checkTriclopsWarp(const TriclopsWarp &warp, const std::string &file)
{
    const std::string where = file + ": " + warpName(warp);
    if (warp.coefficientsX < 4 || warp.coefficientsY < 4)
        return std::unexpected(where + ": NumberCoefs " + std::to_string(warp.coefficientsX) + " "
                               + std::to_string(warp.coefficientsY) + " is too few for a cubic B-spline (4 4 at least)");
    const std::size_t expected = std::size_t(warp.coefficientsX) * std::size_t(warp.coefficientsY);
    if (warp.coefficients.size() != expected)
        return std::unexpected(where + ": " + std::to_string(warp.coefficients.size()) + " coefficients, NumberCoefs says "
                               + std::to_string(warp.coefficientsX) + "x" + std::to_string(warp.coefficientsY));
    if (auto ok = checkKnots(warp.knotsX, warp.coefficientsX, "X", where); !ok)
        return ok;
    if (auto ok = checkKnots(warp.knotsY, warp.coefficientsY, "Y", where); !ok)
        return ok;
    return {};
}

double evaluateTriclopsWarp(const TriclopsWarp &warp, double u, double v)
{
    const CubicSplineWeights wx = cubicSplineWeights(warp.knotsX, u);
    const CubicSplineWeights wy = cubicSplineWeights(warp.knotsY, v);
    const std::size_t ny = static_cast<std::size_t>(warp.coefficientsY);
    double sum = 0.0;
    for (std::size_t a = 0; a < 4; ++a) {
        const double *c = warp.coefficients.data() + (std::size_t(wx.first) + a) * ny + std::size_t(wy.first);
        sum += wx.weights[a] * (wy.weights[0] * c[0] + wy.weights[1] * c[1] + wy.weights[2] * c[2] + wy.weights[3] * c[3]);
    }
    return sum;
}

std::expected<RectificationMaps, std::string> triclopsWarpMaps(const TriclopsCalibration &calibration,
                                                               const TriclopsCamera &camera, ImageSize size,
                                                               TriclopsWarpDirection direction)
{
    const ImageSize sensor = calibration.sensorResolution;
    if (size.width <= 0 || size.height <= 0)
        return std::unexpected(calibration.source + ": no image size to make the rectification maps for (" + sizeText(size)
                               + ")");
    // The warps are normalised per axis: at another aspect ratio they would stretch the image.
    const double aspect = double(size.width) / size.height;
    const double sensorAspect = double(sensor.width) / sensor.height;
    if (std::abs(aspect - sensorAspect) > 0.01 * sensorAspect)
        return std::unexpected(calibration.source + ": the warps are for the " + sizeText(sensor)
                               + " sensor's aspect ratio, not for " + sizeText(size) + " images");
    auto warps = cameraWarps(calibration, camera, direction);
    if (!warps)
        return std::unexpected(warps.error());

    RectificationMaps maps;
    maps.size = size;
    const std::size_t pixels = std::size_t(size.width) * std::size_t(size.height);
    maps.x.resize(pixels);
    maps.y.resize(pixels);
    WarpSampler xs(*warps->first, size), ys(*warps->second, size);
    for (int y = 0; y < size.height; ++y) {
        xs.startRow(y);
        ys.startRow(y);
        float *outX = maps.x.data() + std::size_t(y) * std::size_t(size.width);
        float *outY = maps.y.data() + std::size_t(y) * std::size_t(size.width);
        for (int x = 0; x < size.width; ++x) {
            outX[x] = static_cast<float>(xs.at(x) * size.width - 0.5);
            outY[x] = static_cast<float>(ys.at(x) * size.height - 0.5);
        }
    }
    return maps;
}

std::expected<StereoCalibration, std::string> triclopsRawCalibration(const TriclopsCalibration &calibration,
                                                                     std::string fileText)
{
    auto geometry = triclopsRectifiedGeometry(calibration, calibration.sensorResolution);
    if (!geometry)
        return geometry;
    // Everything the maps need is checked now, so that a bad file fails when it is read rather
    // than at the first frame.
    const std::pair<const TriclopsCamera *, const char *> cameras[] = {
        {calibration.leftCamera(), "left camera (a BeginCamera block at Position -1 0 0)"},
        {calibration.rightCamera(), "right camera (a BeginCamera block at Position 0 0 0)"},
    };
    for (const auto &[camera, what] : cameras) {
        if (!camera)
            return std::unexpected(calibration.source + ": no " + what + ", whose warps would rectify its raw frames");
        if (auto warps = cameraWarps(calibration, *camera, TriclopsWarpDirection::RectifiedToRaw); !warps)
            return std::unexpected(warps.error());
    }
    geometry->source = calibration.source + " (Point Grey's factory calibration: its B-spline warps rectify raw "
        + sizeText(calibration.sensorResolution) + " frames)";
    geometry->warp = std::make_shared<const TriclopsRectification>(calibration, std::move(fileText));
    return geometry;
}

} // namespace stereoavoid
