#include "app/CommandLine.h"

#include "core/base/QtText.h"
#include "core/capture/SourceFactory.h"
#include "core/settings/ParameterTable.h"
#include "core/settings/ProfileFile.h"
#include "core/settings/SettingsCheck.h"
#include "core/settings/TriclopsProfile.h"

#include <QCommandLineOption>
#include <QRegularExpression>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <type_traits>

namespace stereoavoid {

namespace {

QString valueName(const ParameterSpec &spec)
{
    switch (spec.kind) {
    case ParameterKind::Integer: return QStringLiteral("N");
    case ParameterKind::Real: return QStringLiteral("X");
    case ParameterKind::Choice: // a choice among numbers (--downscale 1|2|4) is a number
        return std::isdigit(static_cast<unsigned char>(spec.choices.front().front())) ? QStringLiteral("N")
                                                                                      : QStringLiteral("NAME");
    case ParameterKind::Fractions: return QStringLiteral("TOP,BOTTOM");
    }
    return QStringLiteral("VALUE");
}

// An option that is not a parameter: a source, a mode, an output, teleoperation. --help lists
// them in this order, before the parameters.
struct OptionRow {
    std::string_view name;
    std::string_view valueName; // empty: a switch
    std::string_view help;
};

constexpr OptionRow kOptions[] = {
    {"headless", "", "No window: print one JSON object per frame on stdout."},
    {"screenshot", "DIR",
     "Run the operator window and save one PNG of it per processed frame into DIR, then exit; with -platform "
     "offscreen it needs no display."},
    {"window-size", "WxH",
     "Size of the operator window in pixels, as 1280x800 (from 320x240 to 7680x4320). Default: 1280x800 with "
     "--screenshot, else the last session's size."},
    {"screenshot-view", "main|teleop",
     "With --screenshot: which window each picture shows, the operator window (main, the default) or the "
     "teleoperation view (teleop), at --window-size."},
    {"disparity", "FILE",
     "Decide on a given disparity map (8- or 16-bit PNG/PGM, float PFM) instead of capturing."},
    {"source", "SPEC",
     "Where pairs come from: sample (the bundled Bumblebee2 scenes, the default), dc1394[:GUID] (a Bumblebee2 on "
     "IEEE-1394), v4l2:N (a side-by-side USB stereo camera), video:FILE (side-by-side video), dir:PATH (a folder of "
     "pairs), replay:DIR (a recording), sim:COURSE (a simulated course: a file or a bundled name)."},
    {"frames", "N", "Stop after N frames."},
    {"loop", "", "Start a folder, video or recording again at its end."},
    {"fps", "X",
     "Playback rate of folders, videos and recordings in frames per second (0: as fast as they can be processed). "
     "Default: a recording's own pace, a video's frame rate, 4 for the sample, as fast as possible for folders."},
    {"swap-left-right", "", "Left and right the other way round: for a camera or video wired the other way."},
    {"record", "DIR", "Record the raw pairs losslessly into DIR as a session that --source replay:DIR plays back."},
    {"left", "FILE", "Left (reference) image of a stereo pair."},
    {"right", "FILE", "Right image of a stereo pair."},
    {"calibration", "FILE",
     "Stereo calibration: OpenCV YAML/XML (M1 D1 M2 D2 R T ...), a ROS camera_info pair (left.yaml, right.yaml) or "
     "BoofCV stereo.yaml. Without it, pairs are taken as rectified."},
    {"save-disparity", "PATH", "Save the disparity map as a 16-bit PNG, value = round(d x 256), 0 = invalid."},
    {"save-decision-map", "PATH",
     "Save the map the decisions used (the disparity map after --fill) in the encoding of --save-disparity."},
    {"save-rectified", "DIR", "Save the rectified pair into DIR as NNNNNN_left.png and NNNNNN_right.png."},
    {"report", "FILE",
     "Write one row per frame into FILE.csv or FILE.jsonl: the source, every window's statistics, the three "
     "decisions and the timings."},
    {"sweep", "NAME=VALUES",
     "Decide every frame again for each value of a decision parameter: threshold=FROM:TO:STEP, rate=FROM:TO:STEP, "
     "method=A,B,... or invalid=A,B (repeatable: every combination). Writes a CSV per setting and frame, a summary "
     "CSV and a PNG plot next to --report (default sweep.csv)."},
    {"evaluate", "COURSE",
     "Run a simulated course once per method (mean, threshold, multi) in closed loop, without a window, with the "
     "given matcher and settings: a file (COURSE.json) or a bundled name (repeatable). Writes one row per course and "
     "method into --report (CSV or JSON lines; default: CSV on standard output) and a PNG of the paths beside it."},
    {"calibrate", "DIR",
     "Calibrate the stereo camera from the chessboard pairs in DIR (the layouts of dir:PATH) and write --output."},
    {"board", "COLSxROWS", "With --calibrate: the chessboard's inner corners, COLSxROWS (9x6)."},
    {"square", "METRES", "With --calibrate: the side of one square in metres (0.025)."},
    {"output", "FILE", "With --calibrate: the calibration file to write (OpenCV YAML)."},
    {"ros-output", "DIR", "With --calibrate: also write left.yaml and right.yaml (ROS camera_info) into DIR."},
    {"udp", "HOST:PORT",
     "Send one JSON datagram per frame (the suggestion, raw and held, per-window fraction and mean, latency) to "
     "HOST:PORT. Only sends; listens on no port."},
    {"hold-frames", "K",
     "A new direction must come this many frames in a row before the suggestion changes (0: at once)."},
    {"hold-ms", "D", "A new direction must last this many milliseconds before the suggestion changes (0: at once)."},
    {"stale-ms", "X",
     "Watchdog, always on: with no fresh result for this many milliseconds the suggestion becomes stop, with why, "
     "and stop is sent again every 100 ms until a fresh result (50 to 10000; default 500)."},
    {"profile", "FILE",
     "Start from the settings of a profile (JSON saved by the tuning panel, or a Point Grey Triclops .cal file's "
     "stored stereo settings); options given on the command line override it."},
    {"list-cameras", "",
     "List the cameras on this machine, one per line as SPEC  MODEL (VENDOR), where SPEC is what --source takes; "
     "\"no camera found\" when there is none."},
    {"exposure", "auto|V",
     "Camera exposure: auto, or a value in the camera's own units and range (dc1394 and v4l2 cameras only)."},
    {"gain", "auto|V", "Camera gain: auto, or a value in the camera's own units and range (dc1394 and v4l2 cameras only)."},
    {"shutter", "auto|V",
     "Camera shutter (integration time): auto, or a value in the camera's own units and range (dc1394 cameras)."},
    {"white-balance", "auto|U,V",
     "Camera white balance: auto, or the blue (U) and red (V) values in the camera's own units (dc1394; v4l2: auto)."},
    {"log-rules", "RULES", "Logging filter rules, e.g. \"stereoavoid.*.debug=true\"."},
};

// Options that QGuiApplication takes for itself (-platform offscreen, -style, ...). The command
// line is read before any application object exists, so they must be known here.
constexpr const char *kQtOptionsWithValue[] = {"platform", "platformpluginpath", "platformtheme", "plugin",
                                               "display", "geometry", "qwindowgeometry", "qwindowicon",
                                               "qwindowtitle", "style", "stylesheet", "session", "name", "title",
                                               "visual"};
constexpr const char *kQtSwitches[] = {"reverse", "widgetcount", "nograb", "dograb", "sync"};

// --exposure, --gain, --shutter and --white-balance onto the profile's camera settings, then
// whether the source can take them. A setting is named as the option, or as the profile's key
// when the profile gave it.
std::expected<void, QString> cameraOptions(RunOptions &o, const QCommandLineParser &parser, const QString &profile,
                                           bool calibrate)
{
    std::optional<CameraFeature> first;
    bool firstFromProfile = false;
    for (const CameraFeature feature : kCameraFeatures) {
        const QString name = qs(toString(feature));
        if (parser.isSet(name)) {
            auto value = parseCameraFeatureValue(feature, parser.value(name).toStdString());
            if (!value)
                return std::unexpected(QStringLiteral("--%1: %2").arg(name, QString::fromStdString(value.error())));
            o.settings.camera[feature] = *value;
        }
        if (!first && o.settings.camera[feature]) {
            first = feature;
            firstFromProfile = !parser.isSet(name);
        }
    }
    if (!first)
        return {};
    QString what;
    if (o.disparityFile)
        what = QStringLiteral("--disparity (a given map)");
    else if (o.leftFile)
        what = QStringLiteral("--left/--right (a pair of files)");
    else if (calibrate)
        what = QStringLiteral("--calibrate (a folder of pictures)");
    else if (auto checked = checkCameraSettings(o.sourceSpec.value_or(QStringLiteral("sample")).toStdString(),
                                                o.settings.camera);
             checked)
        return {};
    else
        what = o.sourceSpec.value_or(QStringLiteral("sample"));
    const QString name = firstFromProfile
        ? QStringLiteral("profile %1, key \"camera.%2\"").arg(profile, qs(toString(*first)))
        : QStringLiteral("--%1").arg(qs(toString(*first)));
    return std::unexpected(
        QStringLiteral("%1: %2 has no camera controls (only --source dc1394[:GUID] and v4l2:N cameras have)")
            .arg(name, what));
}

} // namespace

std::expected<Settings, std::string> loadProfileOnto(const QString &path, const Settings &base)
{
    if (!path.endsWith(QLatin1String(".cal"), Qt::CaseInsensitive))
        return loadProfile(path, base);
    auto triclops = readTriclopsCalibration(path.toStdString());
    if (!triclops)
        return std::unexpected(triclops.error());
    return triclopsProfile(*triclops, base, 640);
}

TeleopOptions RunOptions::teleop(TeleopOptions base) const
{
    if (holdFrames)
        base.hold.holdFrames = *holdFrames;
    if (holdMs)
        base.hold.holdMs = *holdMs;
    if (staleMs)
        base.staleMs = *staleMs;
    return base;
}

CommandLine::CommandLine()
{
    m_parser.setApplicationDescription(QStringLiteral(
        "Obstacle avoidance from a stereo camera alone (Kostavelis, Nalpantidis & Gasteratos).\n"
        "Splits the disparity map into left, center and right windows and suggests forward, left,\n"
        "right or rotate with the mean, threshold and multi-threshold methods.\n"
        "Without --headless the operator window opens; without a source the bundled sample plays."));
    m_parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    m_parser.addHelpOption();
    m_parser.addVersionOption();

    for (const OptionRow &row : kOptions)
        m_parser.addOption({qs(row.name), qs(row.help), qs(row.valueName)});
    const auto addQtOption = [this](const char *name, const QString &valueName) {
        QCommandLineOption option(QString::fromLatin1(name), QStringLiteral("Qt option"), valueName);
        option.setFlags(QCommandLineOption::HiddenFromHelp);
        m_parser.addOption(option);
    };
    for (const char *name : kQtOptionsWithValue)
        addQtOption(name, QStringLiteral("VALUE"));
    for (const char *name : kQtSwitches)
        addQtOption(name, QString());

    const Settings defaults;
    for (const ParameterSpec &spec : parameterTable()) {
        QString help = qs(spec.help);
        if (!spec.unit.empty())
            help += QStringLiteral(" [%1]").arg(qs(spec.unit));
        help += QStringLiteral(". Allowed: %1; default: %2.")
                    .arg(qs(spec.allowed()), QString::fromStdString(spec.format(spec.read(defaults))));
        m_parser.addOption({qs(spec.key), help, valueName(spec)});
    }
}

CommandLine::Outcome CommandLine::parse(const QStringList &arguments)
{
    m_options = RunOptions{};
    RunOptions &o = m_options;
    m_badInput = false;
    if (!m_parser.parse(arguments)) {
        m_error = m_parser.errorText();
        return Outcome::BadUsage;
    }
    const auto given = [this](const char *name) { return m_parser.isSet(QLatin1String(name)); };
    // The last value given; empty when the option is not.
    const auto text = [this](const char *name) { return m_parser.value(QLatin1String(name)); };
    const auto optionalText = [&](const char *name) { return given(name) ? std::optional(text(name)) : std::nullopt; };
    const auto usage = [this](const QString &message) {
        m_error = message;
        return Outcome::BadUsage;
    };
    // A number option's value into `target` (left as it is when the option is not given); false,
    // with "--NAME: 'TEXT' is PROBLEM; allowed: ALLOWED", when it is not one from minimum to maximum.
    const auto number = [&]<typename T>(const char *name, T &target, T minimum, T maximum, const char *problem,
                                        const QString &allowed) {
        if (!given(name))
            return true;
        bool ok = false;
        if constexpr (std::is_floating_point_v<T>)
            target = text(name).toDouble(&ok);
        else
            target = text(name).toLongLong(&ok);
        if (ok && target >= minimum && target <= maximum)
            return true;
        m_error = QStringLiteral("--%1: '%2' is %3; allowed: %4")
                      .arg(QLatin1String(name), text(name), QLatin1String(problem), allowed);
        return false;
    };
    const auto wholeNumber = [&](const char *name, long long maximum, long long &target) {
        return number(name, target, 0LL, maximum, "out of range",
                      QStringLiteral("a whole number from 0 to %1").arg(maximum));
    };

    if (given("help") || given("help-all")) {
        m_helpAll = given("help-all");
        return Outcome::ShowHelp;
    }
    if (given("version"))
        return Outcome::ShowVersion;
    if (!m_parser.positionalArguments().isEmpty())
        return usage(QStringLiteral("unexpected argument '%1' (options start with --; see --help)")
                         .arg(m_parser.positionalArguments().constFirst()));
    if (given("list-cameras")) {
        o.mode = RunOptions::Mode::ListCameras;
        return Outcome::Run;
    }

    // Every option but --sweep names one thing: given twice, which one was meant is a guess.
    for (const OptionRow &row : kOptions) {
        const QString name = qs(row.name);
        if (row.name == "sweep" || row.name == "evaluate" || row.valueName.empty())
            continue;
        if (const qsizetype count = m_parser.values(name).size(); count > 1)
            return usage(QStringLiteral("--%1 is given %2 times; give it once").arg(name).arg(count));
    }

    if (given("profile")) {
        // The profile first, so that what the command line gives goes on top of it.
        const QString path = text("profile");
        const auto loaded = loadProfileOnto(path, o.settings);
        if (!loaded) {
            m_badInput = true;
            return usage(QString::fromStdString(loaded.error()));
        }
        o.settings = *loaded;
        o.profileFile = path;
    }
    for (const ParameterSpec &spec : parameterTable()) {
        const QString name = qs(spec.key);
        if (!m_parser.isSet(name))
            continue;
        const QStringList values = m_parser.values(name);
        if (values.size() > 1)
            return usage(QStringLiteral("--%1 is given %2 times; give it once").arg(name).arg(values.size()));
        const QString &value = values.constFirst();
        if (spec.key == "threshold" && value.endsWith(QLatin1Char('m'))) {
            // T as a distance; it becomes pixels once the calibration is known.
            bool ok = false;
            const double metres = value.chopped(1).toDouble(&ok);
            if (!ok || !(metres > 0.0) || !std::isfinite(metres))
                return usage(QStringLiteral("--threshold: '%1' is not a distance; allowed: pixels (120) or metres "
                                            "greater than 0 (0.5m)")
                                 .arg(value));
            o.thresholdMetres = metres;
            continue;
        }
        const auto applied = applyParameter(o.settings, spec.key, value.toStdString());
        if (!applied)
            return usage(QStringLiteral("--%1: %2").arg(name, QString::fromStdString(applied.error())));
        o.givenParameters.emplace_back(spec.key);
    }
    if (auto valid = o.settings.matcher.validate(); !valid)
        return usage(QString::fromStdString(valid.error()));
    if (!o.thresholdMetres) {
        // A value the profile set and the command line left is named as the profile's key.
        const QString profile = given("profile") ? text("profile") : QString();
        const auto name = [&](std::string_view key) {
            const bool fromCommandLine = std::find(o.givenParameters.begin(), o.givenParameters.end(), key)
                != o.givenParameters.end();
            if (profile.isEmpty() || fromCommandLine)
                return optionName(key);
            return "profile " + profile.toStdString() + ", key \"" + std::string(key) + "\"";
        };
        if (auto reachable = checkReachable(o.settings, 0, name); !reachable)
            return usage(QString::fromStdString(reachable.error()));
    }

    o.disparityFile = optionalText("disparity");
    o.leftFile = optionalText("left");
    o.rightFile = optionalText("right");
    o.calibrationFile = optionalText("calibration");
    o.sourceSpec = optionalText("source");
    o.saveDisparity = text("save-disparity");
    o.saveDecisionMap = text("save-decision-map");
    o.saveRectifiedDir = text("save-rectified");
    o.recordDir = text("record");
    o.loop = given("loop");
    o.swapLeftRight = given("swap-left-right");
    if (!number("frames", o.frames, 1LL, std::numeric_limits<long long>::max(), "not a whole number of frames",
                QStringLiteral("1 or more"))
        || !number("fps", o.framesPerSecond, 0.0, 1000.0, "out of range", QStringLiteral("a number from 0 to 1000")))
        return Outcome::BadUsage;
    if (o.leftFile.has_value() != o.rightFile.has_value())
        return usage(o.leftFile ? QStringLiteral("--left needs --right: a stereo pair is two images")
                                : QStringLiteral("--right needs --left: a stereo pair is two images"));
    if (int(o.disparityFile.has_value()) + int(o.leftFile.has_value()) + int(o.sourceSpec.has_value()) > 1)
        return usage(
            QStringLiteral("--source, --left/--right and --disparity are different sources; give exactly one"));
    if (auto camera = cameraOptions(o, m_parser, given("profile") ? text("profile") : QString(), given("calibrate")); !camera)
        return usage(camera.error());
    if (o.disparityFile && (!o.saveRectifiedDir.isEmpty() || !o.recordDir.isEmpty()))
        return usage(QStringLiteral("--disparity decides on a given map: --save-rectified and --record need stereo pairs"));
    if (o.disparityFile && o.calibrationFile && o.settings.decision.ground.mode == GroundMode::Off)
        return usage(QStringLiteral("--disparity decides on a given map: --calibration is used there only for the "
                                    "floor of --ground model or fit"));
    if (o.thresholdMetres && o.disparityFile)
        return usage(QStringLiteral("--threshold in metres needs a calibration to become pixels; a map given with "
                                    "--disparity has none"));
    // A given map is decided on as it is (SPEC 4d): its holes are filled only when --fill asks.
    if (o.disparityFile && !given("fill"))
        o.settings.decision.fill.mode = FillMode::Off;
    if (o.disparityFile && given("downscale") && o.settings.downscale != 1)
        return usage(QStringLiteral("--downscale reduces stereo pairs before matching; a map given with --disparity "
                                    "is decided on at its own size"));

    for (const QString &value : m_parser.values(QStringLiteral("sweep"))) {
        auto axis = parseSweepAxis(value.toStdString());
        if (!axis)
            return usage(QString::fromStdString(axis.error()));
        o.sweeps.push_back(std::move(*axis));
    }
    o.screenshotDir = text("screenshot");
    o.reportFile = text("report");
    if (!o.reportFile.isEmpty() && !o.reportFile.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive)
        && !o.reportFile.endsWith(QLatin1String(".jsonl"), Qt::CaseInsensitive))
        return usage(QStringLiteral("--report: '%1' is neither FILE.csv nor FILE.jsonl").arg(o.reportFile));
    const bool headless = given("headless"), screenshot = given("screenshot");
    if (screenshot && o.screenshotDir.isEmpty())
        return usage(QStringLiteral("--screenshot needs the folder to save the pictures into"));
    if (headless && screenshot)
        return usage(QStringLiteral("--headless and --screenshot are two modes; give one"));
    if (screenshot && o.disparityFile)
        return usage(
            QStringLiteral("--screenshot runs the operator window on stereo pairs; --disparity needs --headless"));
    if (given("window-size")) {
        const auto size = QRegularExpression(QStringLiteral("^(\\d{1,5})x(\\d{1,5})$")).match(text("window-size"));
        const int width = size.hasMatch() ? size.captured(1).toInt() : 0;
        const int height = size.hasMatch() ? size.captured(2).toInt() : 0;
        if (width < 320 || width > 7680 || height < 240 || height > 4320)
            return usage(QStringLiteral("--window-size: '%1' is not WxH from 320x240 to 7680x4320")
                             .arg(text("window-size")));
        if (headless || !o.sweeps.empty() || given("evaluate") || given("calibrate"))
            return usage(QStringLiteral("--window-size sizes the operator window; this run has none"));
        o.windowSize = QSize(width, height);
    }
    if (given("screenshot-view")) {
        const QString view = text("screenshot-view");
        if (view != QLatin1String("main") && view != QLatin1String("teleop"))
            return usage(QStringLiteral("--screenshot-view: '%1' is not one of main or teleop").arg(view));
        if (!screenshot)
            return usage(QStringLiteral("--screenshot-view chooses what --screenshot pictures; give --screenshot DIR"));
        o.screenshotView = view == QLatin1String("teleop") ? RunOptions::ScreenshotView::Teleop
                                                           : RunOptions::ScreenshotView::Main;
    }
    long long holdFrames = 0, holdMs = 0, staleMs = kDefaultStaleMs;
    if (!wholeNumber("hold-frames", 1000, holdFrames) || !wholeNumber("hold-ms", 60000, holdMs)
        || !number("stale-ms", staleMs, static_cast<long long>(kMinStaleMs), static_cast<long long>(kMaxStaleMs), "out of range",
                   QStringLiteral("a whole number of milliseconds from %1 to %2 (the watchdog cannot be turned off)")
                       .arg(kMinStaleMs)
                       .arg(kMaxStaleMs)))
        return Outcome::BadUsage;
    if (given("hold-frames"))
        o.holdFrames = static_cast<int>(holdFrames);
    if (given("hold-ms"))
        o.holdMs = holdMs;
    if (given("stale-ms"))
        o.staleMs = staleMs;
    o.udpTarget = text("udp");
    if (given("calibrate")) {
        o.calibrate = {text("calibrate"), text("board"), text("square").toDouble(), text("output"), text("ros-output")};
        if (o.calibrate.board.isEmpty())
            return usage(QStringLiteral("--calibrate needs --board COLSxROWS (inner corners, as in 9x6)"));
        if (!given("square"))
            return usage(QStringLiteral("--calibrate needs --square METRES (the side of one square, as in 0.025)"));
        o.mode = RunOptions::Mode::Calibrate;
        return Outcome::Run;
    }
    if (!o.sweeps.empty() && screenshot)
        return usage(QStringLiteral("--sweep runs without a window; it cannot be combined with --screenshot"));
    if (given("evaluate")) {
        for (const char *other : {"source", "left", "disparity", "screenshot", "sweep", "udp", "record", "headless"}) {
            if (given(other))
                return usage(QStringLiteral("--evaluate runs its courses as sources, without a window; it cannot be "
                                            "combined with --%1")
                                 .arg(QLatin1String(other)));
        }
        o.evaluateCourses = m_parser.values(QStringLiteral("evaluate"));
        o.mode = RunOptions::Mode::Evaluate;
        o.logRules = text("log-rules");
        return Outcome::Run;
    }
    o.mode = headless || !o.sweeps.empty() ? RunOptions::Mode::Headless
             : screenshot                  ? RunOptions::Mode::Screenshot
                                           : RunOptions::Mode::Gui;
    o.logRules = text("log-rules");
    return Outcome::Run;
}

QString CommandLine::helpText() const
{
    QString text = m_parser.helpText();
    if (!m_helpAll)
        return text;
    text += QStringLiteral("\nQt options (read by the window; see the QGuiApplication documentation):\n");
    for (const char *name : kQtOptionsWithValue)
        text += QStringLiteral("  -%1 <VALUE>\n").arg(QLatin1String(name));
    for (const char *name : kQtSwitches)
        text += QStringLiteral("  -%1\n").arg(QLatin1String(name));
    return text;
}

} // namespace stereoavoid
