#include "core/calibration/triclops/TriclopsFile.h"

#include "core/base/SizeText.h"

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

// Fields only stored (never computed with) take any int; sizes, disparities and masks are bounded
// by kLargestImageSide.
constexpr int kIntMin = std::numeric_limits<int>::min();
constexpr int kIntMax = std::numeric_limits<int>::max();
// Point Grey's warps have 8 or 9 coefficients an axis (and 4 more knots); too few for a cubic
// B-spline is left to checkTriclopsWarp, which names the warp.
constexpr int kMostCoefficients = 1024;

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

    // Exactly `count` whole numbers, each in [low, high], so that nothing computed from them
    // overflows.
    std::expected<std::vector<int>, std::string> integers(const Tokens &t, int count,
                                                          int low = std::numeric_limits<int>::min(),
                                                          int high = std::numeric_limits<int>::max()) const
    {
        const std::size_t given = t.size() - 1;
        if (given != static_cast<std::size_t>(count))
            return failHere(t[0] + " needs " + std::to_string(count) + (count == 1 ? " whole number" : " whole numbers")
                            + ", not " + std::to_string(given) + (given ? " (\"" + joined(t, 1) + "\")" : ""));
        std::vector<int> out;
        for (std::size_t i = 1; i < t.size(); ++i) {
            long long v = 0;
            if (!parseInteger(t[i], v))
                return failHere(t[0] + ": \"" + t[i] + "\" is not a whole number");
            if (v < low || v > high)
                return failHere(t[0] + ": " + t[i] + " is out of range (" + std::to_string(low) + " to "
                                + std::to_string(high) + ")");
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
    const auto setInts = [&](int count, int low, int high,
                             const std::function<void(const std::vector<int> &)> &set) -> std::expected<void, std::string> {
        auto v = integers(t, count, low, high);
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
        done = setInts(1, kIntMin, kIntMax, [&](const auto &v) { c.buildNumber = v[0]; });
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
        done = setInts(2, 1, kLargestImageSide, [&](const auto &v) { c.sensorResolution = {v[0], v[1]}; }); // columns rows
    } else if (key == "Resolution") {
        done = setInts(2, 1, kLargestImageSide, [&](const auto &v) { s.resolution = {v[1], v[0]}; }); // rows columns
    } else if (key == "Disparity") {
        // Below the processing width too: checked once Resolution is known.
        done = setInts(2, 0, kLargestImageSide, [&](const auto &v) {
            s.minDisparity = v[0];
            s.maxDisparity = v[1];
        });
    } else if (key == "StereoMaskSize") {
        done = setInts(1, 1, kLargestImageSide, [&](const auto &v) { s.stereoMaskSize = v[0]; });
    } else if (key == "EdgeMaskSize") {
        done = setInts(1, 0, kLargestImageSide, [&](const auto &v) { s.edgeMaskSize = v[0]; });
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
        done = setInts(1, kIntMin, kIntMax, [&](const auto &v) { s.textureMapping = v[0]; });
    } else if (key == "UniqueValidation") {
        done = setFlag(s.uniqueValidation);
    } else if (key == "UniqueValidationThreshold") {
        done = setNumbers(1, [&](const auto &v) { s.uniqueThreshold = v[0]; });
    } else if (key == "UniqueValidationMapping") {
        done = setInts(1, kIntMin, kIntMax, [&](const auto &v) { s.uniqueMapping = v[0]; });
    } else if (key == "SurfaceValidation") {
        done = setFlag(s.surfaceValidation);
    } else if (key == "SurfaceValidationMapping") {
        done = setInts(1, kIntMin, kIntMax, [&](const auto &v) { s.surfaceMapping = v[0]; });
    } else if (key == "SurfaceValidationDifference") {
        done = setNumbers(1, [&](const auto &v) { s.surfaceDifference = v[0]; });
    } else if (key == "SurfaceValidationSize") {
        done = setInts(1, kIntMin, kIntMax, [&](const auto &v) { s.surfaceSize = v[0]; });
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
        auto v = integers(t, 1, 1, 4 + kMostCoefficients);
        if (!v)
            return std::unexpected(v.error());
        m_knots = (*v)[0];
    } else if (key == "KnotsX" || key == "KnotsY") {
        auto v = numbers(t, m_knots);
        if (!v)
            return std::unexpected(v.error());
        (key == "KnotsX" ? warp.knotsX : warp.knotsY) = *v;
    } else if (key == "NumberCoefs") {
        auto v = integers(t, 2, 1, kMostCoefficients);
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
    // A disparity of the image's width or more matches nothing.
    const int columns = c.stereo.resolution.width;
    if (c.stereo.maxDisparity >= columns)
        return std::unexpected(m_name + ": Disparity " + std::to_string(c.stereo.minDisparity) + " "
                               + std::to_string(c.stereo.maxDisparity) + " reaches past the " + std::to_string(columns)
                               + " columns of Resolution (largest allowed " + std::to_string(columns - 1) + ")");
    if (c.stereo.stereoMaskSize <= 0)
        return std::unexpected(m_name + ": StereoMaskSize must be positive");
    if (c.stereo.stereoMaskSize > columns || c.stereo.edgeMaskSize > columns)
        return std::unexpected(m_name + ": StereoMaskSize " + std::to_string(c.stereo.stereoMaskSize)
                               + " and EdgeMaskSize " + std::to_string(c.stereo.edgeMaskSize)
                               + " must fit in the " + std::to_string(columns) + " columns of Resolution");
    return c;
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

} // namespace stereoavoid
