#include "core/settings/ParameterTable.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

namespace stereoavoid {

namespace {

std::string number(double value)
{
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::expected<double, std::string> parseNumber(std::string_view text)
{
    double value = 0.0;
    const char *end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        return std::unexpected("'" + std::string(text) + "' is not a number");
    return value;
}

// Builders for the common shapes of row; `field` gives access to the setting.
template <typename Field>
ParameterSpec numberRow(std::string_view key, std::string_view label, std::string_view group, ParameterKind kind,
                        double minimum, double maximum, std::string_view unit, std::string_view help, Field field)
{
    ParameterSpec p;
    p.key = key;
    p.label = label;
    p.group = group;
    p.kind = kind;
    p.minimum = minimum;
    p.maximum = maximum;
    p.unit = unit;
    p.help = help;
    p.read = [field](const Settings &s) { return ParameterValue(double(field(const_cast<Settings &>(s)))); };
    p.write = [field](Settings &s, const ParameterValue &v) {
        auto &target = field(s);
        target = static_cast<std::remove_reference_t<decltype(target)>>(std::get<double>(v));
    };
    return p;
}

template <typename Field>
ParameterSpec integerRow(std::string_view key, std::string_view label, std::string_view group, double minimum,
                         double maximum, std::string_view unit, std::string_view help, Field field)
{
    return numberRow(key, label, group, ParameterKind::Integer, minimum, maximum, unit, help, field);
}

template <typename Field>
ParameterSpec realRow(std::string_view key, std::string_view label, std::string_view group, double minimum,
                      double maximum, std::string_view unit, std::string_view help, Field field)
{
    return numberRow(key, label, group, ParameterKind::Real, minimum, maximum, unit, help, field);
}

// A number that may be unset, stored as std::optional<double>: NaN stands for unset.
template <typename Field>
ParameterSpec optionalRealRow(std::string_view key, std::string_view label, std::string_view group, double minimum,
                              double maximum, bool minimumExclusive, std::string_view unit, std::string_view help,
                              Field field)
{
    ParameterSpec p;
    p.key = key;
    p.label = label;
    p.group = group;
    p.kind = ParameterKind::Real;
    p.minimum = minimum;
    p.maximum = maximum;
    p.minimumExclusive = minimumExclusive;
    p.optional = true;
    p.unit = unit;
    p.help = help;
    p.read = [field](const Settings &s) {
        const std::optional<double> &value = field(const_cast<Settings &>(s));
        return ParameterValue(value ? *value : std::numeric_limits<double>::quiet_NaN());
    };
    p.write = [field](Settings &s, const ParameterValue &v) {
        const double value = std::get<double>(v);
        field(s) = std::isnan(value) ? std::nullopt : std::optional<double>(value);
    };
    return p;
}

// A choice stored as an enum with toString / fromString functions.
template <typename Field, typename Parse>
ParameterSpec choiceRow(std::string_view key, std::string_view label, std::string_view group,
                        std::vector<std::string_view> choices, std::string_view help, Field field, Parse parse)
{
    ParameterSpec p;
    p.key = key;
    p.label = label;
    p.group = group;
    p.kind = ParameterKind::Choice;
    p.choices = std::move(choices);
    p.help = help;
    p.read = [field](const Settings &s) {
        return ParameterValue(std::string(toString(field(const_cast<Settings &>(s)))));
    };
    p.write = [field, parse](Settings &s, const ParameterValue &v) { field(s) = *parse(std::get<std::string>(v)); };
    return p;
}


int roundUpTo16(double value)
{
    return 16 * std::max(1, static_cast<int>(std::ceil(value / 16.0 - 1e-9)));
}

// A change of downscale factor rescales T and the search range with the image, so that they keep
// their distances: T by the ratio of the factors, the range rounded outwards (never nearer than the
// range before: a near obstacle seen before stays inside it). Rows are read in table order, so a
// T or range given with the factor (command line, profile) is applied after this.
void changeDownscale(Settings &s, int downscale)
{
    const double ratio = double(s.downscale) / double(downscale);
    if (ratio != 1.0) {
        SearchRange &range = s.matcher.range;
        const int top = range.minDisparity + range.numDisparities;
        range.minDisparity = static_cast<int>(std::floor(range.minDisparity * ratio));
        range.numDisparities = std::min(1024, roundUpTo16(top * ratio - range.minDisparity));
        s.decision.threshold *= ratio;
    }
    s.downscale = downscale;
}

std::vector<ParameterSpec> makeTable()
{
    std::vector<ParameterSpec> t;

    // Processing (first: a factor given with T or the range is applied before them).
    {
        ParameterSpec p;
        p.key = "downscale";
        p.label = "Downscale";
        p.group = "processing";
        p.kind = ParameterKind::Choice;
        p.choices = {"1", "2", "4"};
        p.help = "rectify and match at 1/N of the camera's resolution (2: a quarter of the pixels), for a weak "
                 "machine; the views still show the full image. Every pixel option and figure is then in pixels at "
                 "the processed resolution. The factor rescales T's default (120 px at full size is 60 px at 1/2, "
                 "the same distance) and the search range's (256 becomes 128: divided, rounded up to a multiple of "
                 "16); a T or a range given with it is taken as it is, in processed pixels";
        p.read = [](const Settings &s) { return ParameterValue(std::to_string(s.downscale)); };
        p.write = [](Settings &s, const ParameterValue &v) { changeDownscale(s, std::stoi(std::get<std::string>(v))); };
        t.push_back(std::move(p));
    }

    // Decision (SPEC sections 3 and 4).
    t.push_back(choiceRow(
        "method", "Decision method", "decision", {"mean", "threshold", "multi"},
        "mean: the window with the smallest mean disparity; threshold: forward unless the center has too "
        "many pixels above T, then the side with the smaller mean; multi: the window with the fewest pixels "
        "above T, or turn around if all are blocked",
        [](Settings &s) -> auto & { return s.decision.method; }, decisionMethodFromString));
    t.push_back(realRow("threshold", "Threshold T", "decision", 0.0, 1024.0, "px",
                        "disparity above which a pixel counts as a near obstacle, in pixels at the processed resolution "
                        "(120 px is about 0.5 m for a Bumblebee2 at 640x480, 60 px at --downscale 2), or a distance "
                        "such as 0.5m with a calibration",
                        [](Settings &s) -> auto & { return s.decision.threshold; }));
    t.push_back(realRow("rate", "Rate r", "decision", 0.0, 1.0, "",
                        "fraction of a window's pixels above T at which the window counts as blocked",
                        [](Settings &s) -> auto & { return s.decision.rate; }));
    t.push_back(choiceRow("invalid", "Invalid pixels", "decision", {"zero", "exclude", "obstacle"},
                          "zero: count as disparity 0 (as the paper); exclude: leave out of means and rates; "
                          "obstacle: count as the largest disparity of the search range",
                          [](Settings &s) -> auto & { return s.decision.invalid; }, invalidPolicyFromString));
    t.push_back(realRow("min-known", "Known share q", "decision", 0.0, 1.0, "",
                        "a window where less than this share of the pixels was matched is unknown: never "
                        "chosen, and stop when all three are (0: the paper's behaviour, every window known)",
                        [](Settings &s) -> auto & { return s.decision.minKnown; }));
    t.push_back(choiceRow("fill", "Fill holes", "decision", {"near", "far", "off"},
                          "for the decision only, a run of unmatched pixels on a row between two matched ones takes "
                          "the nearer (near: errs toward an obstacle) or farther of the two; the known share still "
                          "counts it unmatched. Default near for computed maps, off for maps given with --disparity",
                          [](Settings &s) -> auto & { return s.decision.fill.mode; }, fillModeFromString));
    t.push_back(integerRow("fill-max-run", "Longest filled run", "decision", 1.0, 4096.0, "px",
                           "runs of unmatched pixels longer than this stay unmatched, in pixels at the processed "
                           "resolution",
                           [](Settings &s) -> auto & { return s.decision.fill.maxRun; }));
    {
        ParameterSpec p;
        p.key = "band";
        p.label = "Row band";
        p.group = "decision";
        p.kind = ParameterKind::Fractions;
        p.minimum = 0.0;
        p.maximum = 1.0;
        p.help = "rows used for the statistics as TOP,BOTTOM fractions of the height, rounded down to whole rows";
        p.read = [](const Settings &s) { return ParameterValue(s.decision.band); };
        p.write = [](Settings &s, const ParameterValue &v) { s.decision.band = std::get<Band>(v); };
        t.push_back(std::move(p));
    }

    // Ground (SPEC 4b).
    t.push_back(choiceRow("ground", "Ground", "ground", {"off", "model", "fit"},
                          "off: every pixel counts, floor included (the paper); model: pixels on the floor of the "
                          "camera's mount (height, pitch) are not obstacles; fit: the floor is fitted to each "
                          "frame's map, starting from the mount, and smoothed over frames. model and fit need a "
                          "calibration and the mount (a simulated course gives both)",
                          [](Settings &s) -> auto & { return s.decision.ground.mode; }, groundModeFromString));
    t.push_back(optionalRealRow("camera-height", "Camera height", "ground", 0.0, 10.0, true, "m",
                                "height of the left camera's centre above the floor (no default: a wrong mount "
                                "could take an obstacle for floor)",
                                [](Settings &s) -> auto & { return s.decision.ground.heightM; }));
    t.push_back(optionalRealRow("camera-pitch", "Camera pitch", "ground", -89.0, 89.0, false, "°",
                                "downward tilt of the camera's optical axis, down positive (no default)",
                                [](Settings &s) -> auto & { return s.decision.ground.pitchDeg; }));
    t.push_back(realRow("ground-tolerance", "Floor tolerance", "ground", 0.0, 64.0, "px",
                        "a matched pixel within this disparity of the floor's on its row is floor",
                        [](Settings &s) -> auto & { return s.decision.ground.tolerancePx; }));

    // Disparity map files.
    {
        ParameterSpec p = realRow("disparity-scale", "Disparity scale", "input", 0.0, 65536.0, "",
                                  "a map file's stored value divided by this is the disparity in pixels",
                                  [](Settings &s) -> auto & { return s.disparityEncoding.scale; });
        p.minimumExclusive = true;
        t.push_back(std::move(p));
    }
    t.push_back(realRow("disparity-invalid", "Invalid stored value", "input", -1e9, 1e9, "",
                        "the stored value that means no disparity (NaN and infinity always do)",
                        [](Settings &s) -> auto & { return s.disparityEncoding.invalidValue; }));

    // Stereo matching (OpenCV StereoBM / StereoSGBM, with their meanings).
    {
        ParameterSpec p = choiceRow("matcher", "Matcher", "stereo", {"sad", "bm", "sgbm"},
                                    "sad (default): our SAD block matcher, StereoBM's rules without its blind "
                                    "band (column x searches every d up to x - block / 2); bm: OpenCV StereoBM "
                                    "(blind in the leftmost min + num columns); sgbm: semi-global matching "
                                    "(OpenCV StereoSGBM). Choosing a matcher loads its own defaults (block 15 "
                                    "for sad and bm; block 3, pre-filter cap 63, uniqueness 10 for sgbm); the "
                                    "search range is kept",
                                    [](Settings &s) -> auto & { return s.matcher.kind; }, matcherKindFromString);
        p.write = [](Settings &s, const ParameterValue &v) {
            const SearchRange range = s.matcher.range;
            s.matcher = MatcherParameters::defaultsFor(*matcherKindFromString(std::get<std::string>(v)));
            s.matcher.range = range;
        };
        t.push_back(std::move(p));
    }
    t.push_back(integerRow("min-disparity", "Minimum disparity", "stereo", -1024, 1024, "px",
                           "smallest disparity searched",
                           [](Settings &s) -> auto & { return s.matcher.range.minDisparity; }));
    {
        ParameterSpec p = integerRow("num-disparities", "Number of disparities", "stereo", 16, 1024, "px",
                                     "size of the disparity search range, in pixels at the processed resolution; "
                                     "OpenCV's matchers search nothing in the leftmost min + num columns",
                                     [](Settings &s) -> auto & { return s.matcher.range.numDisparities; });
        p.multipleOf = 16;
        t.push_back(std::move(p));
    }
    {
        ParameterSpec p = integerRow("block-size", "Block size", "stereo", 1, 255, "px",
                                     "side of the square correlation window (SAD for bm: 5 or more)",
                                     [](Settings &s) -> auto & { return s.matcher.blockSize; });
        p.odd = true;
        t.push_back(std::move(p));
    }
    t.push_back(choiceRow("pre-filter-type", "Pre-filter", "stereo", {"normalized", "xsobel"},
                          "bm: normalised response or horizontal Sobel pre-filter",
                          [](Settings &s) -> auto & { return s.matcher.preFilterType; }, preFilterFromString));
    {
        ParameterSpec p = integerRow("pre-filter-size", "Pre-filter size", "stereo", 5, 255, "px",
                                     "bm: window of the normalised response pre-filter",
                                     [](Settings &s) -> auto & { return s.matcher.preFilterSize; });
        p.odd = true;
        t.push_back(std::move(p));
    }
    t.push_back(integerRow("pre-filter-cap", "Pre-filter cap", "stereo", 1, 63, "",
                           "truncation of the pre-filtered image",
                           [](Settings &s) -> auto & { return s.matcher.preFilterCap; }));
    t.push_back(integerRow("texture-threshold", "Texture threshold", "stereo", 0, 100000, "",
                           "bm: a block whose texture is below this has no disparity",
                           [](Settings &s) -> auto & { return s.matcher.textureThreshold; }));
    t.push_back(integerRow("uniqueness-ratio", "Uniqueness ratio", "stereo", 0, 100, "%",
                           "margin by which the best cost must beat the second best",
                           [](Settings &s) -> auto & { return s.matcher.uniquenessRatio; }));
    t.push_back(integerRow("speckle-window-size", "Speckle window", "stereo", 0, 10000, "px",
                           "largest blob of disparity treated as noise and removed (0: off)",
                           [](Settings &s) -> auto & { return s.matcher.speckleWindowSize; }));
    t.push_back(integerRow("speckle-range", "Speckle range", "stereo", 0, 1024, "px",
                           "largest disparity step inside one connected blob, in pixels for every matcher",
                           [](Settings &s) -> auto & { return s.matcher.speckleRange; }));
    t.push_back(integerRow("disp12-max-diff", "Left-right check", "stereo", -1, 1024, "px",
                           "largest left-right disparity difference kept (-1: no check)",
                           [](Settings &s) -> auto & { return s.matcher.disp12MaxDiff; }));
    t.push_back(integerRow("p1", "SGBM P1", "stereo", 0, 1000000, "",
                           "sgbm: penalty for a disparity change of 1 between neighbours (0: 8 x channels x "
                           "block size squared)",
                           [](Settings &s) -> auto & { return s.matcher.p1; }));
    t.push_back(integerRow("p2", "SGBM P2", "stereo", 0, 1000000, "",
                           "sgbm: penalty for larger disparity changes, above P1 (0: 32 x channels x block "
                           "size squared)",
                           [](Settings &s) -> auto & { return s.matcher.p2; }));
    t.push_back(choiceRow("sgbm-mode", "SGBM mode", "stereo", {"sgbm", "hh", "sgbm3way", "hh4"},
                          "sgbm: 5 directions; hh: full 8-direction dynamic programming; sgbm3way: faster; "
                          "hh4: 4 directions",
                          [](Settings &s) -> auto & { return s.matcher.mode; }, semiGlobalModeFromString));
    return t;
}

} // namespace

std::string ParameterSpec::allowed() const
{
    switch (kind) {
    case ParameterKind::Integer:
        return "a whole number from " + number(minimum) + " to " + number(maximum)
            + (multipleOf > 1 ? ", a multiple of " + std::to_string(multipleOf) : "") + (odd ? ", odd" : "");
    case ParameterKind::Real:
        if (minimumExclusive)
            return "a number greater than " + number(minimum) + " and at most " + number(maximum);
        return "a number from " + number(minimum) + " to " + number(maximum);
    case ParameterKind::Choice: {
        std::string list;
        for (std::size_t i = 0; i < choices.size(); ++i)
            list += (i ? (i + 1 == choices.size() ? " or " : ", ") : "") + std::string(choices[i]);
        return list;
    }
    case ParameterKind::Fractions:
        return "TOP,BOTTOM with 0 <= TOP < BOTTOM <= 1";
    }
    return {};
}

std::expected<ParameterValue, std::string> ParameterSpec::parse(std::string_view text) const
{
    const auto outOfRange = [&](std::string_view what) {
        return std::unexpected(std::string(what) + " is out of range; allowed: " + allowed());
    };
    switch (kind) {
    case ParameterKind::Integer:
    case ParameterKind::Real: {
        const auto value = parseNumber(text);
        if (!value)
            return std::unexpected(value.error() + "; allowed: " + allowed());
        const bool belowMinimum = minimumExclusive ? *value <= minimum : *value < minimum;
        if (belowMinimum || *value > maximum)
            return outOfRange(text);
        if (kind == ParameterKind::Integer) {
            if (*value != std::floor(*value))
                return std::unexpected("'" + std::string(text) + "' is not a whole number; allowed: " + allowed());
            if (odd && static_cast<long long>(*value) % 2 == 0)
                return std::unexpected(std::string(text) + " is not odd; allowed: " + allowed());
            if (static_cast<long long>(*value) % multipleOf != 0)
                return std::unexpected(std::string(text) + " is not a multiple of "
                                       + std::to_string(multipleOf) + "; allowed: " + allowed());
        }
        return ParameterValue(*value);
    }
    case ParameterKind::Choice:
        for (std::string_view choice : choices) {
            if (choice == text)
                return ParameterValue(std::string(text));
        }
        return std::unexpected("'" + std::string(text) + "' is not a valid choice; allowed: " + allowed());
    case ParameterKind::Fractions: {
        const auto comma = text.find(',');
        if (comma == std::string_view::npos)
            return std::unexpected("'" + std::string(text) + "' is not a pair; allowed: " + allowed());
        const auto top = parseNumber(text.substr(0, comma));
        const auto bottom = parseNumber(text.substr(comma + 1));
        if (!top || !bottom)
            return std::unexpected((top ? bottom.error() : top.error()) + "; allowed: " + allowed());
        if (*top < minimum || *bottom > maximum || !(*top < *bottom))
            return outOfRange(text);
        return ParameterValue(Band{*top, *bottom});
    }
    }
    return std::unexpected("unknown parameter kind");
}

std::string ParameterSpec::format(const ParameterValue &value) const
{
    if (const auto *real = std::get_if<double>(&value))
        return optional && std::isnan(*real) ? std::string("not given") : number(*real);
    if (const auto *band = std::get_if<Band>(&value))
        return number(band->top) + "," + number(band->bottom);
    return std::get<std::string>(value);
}

std::span<const ParameterSpec> parameterTable()
{
    static const std::vector<ParameterSpec> table = makeTable();
    return table;
}

const ParameterSpec *findParameter(std::string_view key)
{
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.key == key)
            return &spec;
    }
    return nullptr;
}

std::expected<void, std::string> applyParameter(Settings &settings, std::string_view key, std::string_view text)
{
    const ParameterSpec *spec = findParameter(key);
    if (!spec)
        return std::unexpected("unknown parameter '" + std::string(key) + "'");
    auto value = spec->parse(text);
    if (!value)
        return std::unexpected(value.error());
    spec->write(settings, *value);
    return {};
}

} // namespace stereoavoid
