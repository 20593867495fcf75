#include "app/CommandLine.h"

#include "core/settings/ParameterTable.h"
#include "core/settings/ProfileFile.h"
#include "core/settings/TriclopsProfile.h"

#include <QCommandLineOption>

#include <cmath>


namespace stereoavoid {

namespace {

QString qs(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

QString valueName(const ParameterSpec &spec)
{
    switch (spec.kind) {
    case ParameterKind::Integer: return QStringLiteral("N");
    case ParameterKind::Real: return QStringLiteral("X");
    case ParameterKind::Choice: return QStringLiteral("NAME");
    case ParameterKind::Fractions: return QStringLiteral("TOP,BOTTOM");
    }
    return QStringLiteral("VALUE");
}

} // namespace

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

    m_parser.addOption({QStringLiteral("headless"),
                        QStringLiteral("No window: print one JSON object per frame on stdout.")});
    m_parser.addOption({QStringLiteral("screenshot"),
                        QStringLiteral("Run the operator window and save one PNG of it per processed frame into "
                                       "DIR, then exit; with -platform offscreen it needs no display."),
                        QStringLiteral("DIR")});
    m_parser.addOption({QStringLiteral("disparity"),
                        QStringLiteral("Decide on a given disparity map (8- or 16-bit PNG/PGM, float PFM) "
                                       "instead of capturing."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("source"),
                        QStringLiteral("Where pairs come from: sample (the bundled Bumblebee2 scenes, the default), "
                                       "dc1394[:GUID] (a Bumblebee2 on IEEE-1394), v4l2:N (a side-by-side USB stereo "
                                       "camera), video:FILE (side-by-side video), dir:PATH (a folder of pairs), "
                                       "replay:DIR (a recording)."),
                        QStringLiteral("SPEC")});
    m_parser.addOption({QStringLiteral("frames"), QStringLiteral("Stop after N frames."), QStringLiteral("N")});
    m_parser.addOption({QStringLiteral("loop"), QStringLiteral("Start a folder, video or recording again at its end.")});
    m_parser.addOption({QStringLiteral("fps"),
                        QStringLiteral("Playback rate of folders, videos and recordings in frames per second (0: as "
                                       "fast as they can be processed). Default: a recording's own pace, a video's "
                                       "frame rate, 2 for the sample, as fast as possible for folders."),
                        QStringLiteral("X")});
    m_parser.addOption({QStringLiteral("swap-left-right"),
                        QStringLiteral("The camera's halves the other way round (dc1394).")});
    m_parser.addOption({QStringLiteral("record"),
                        QStringLiteral("Record the raw pairs losslessly into DIR as a session that --source "
                                       "replay:DIR plays back."),
                        QStringLiteral("DIR")});
    m_parser.addOption({QStringLiteral("left"), QStringLiteral("Left (reference) image of a stereo pair."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("right"), QStringLiteral("Right image of a stereo pair."), QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("calibration"),
                        QStringLiteral("Stereo calibration: OpenCV YAML/XML (M1 D1 M2 D2 R T ...), a ROS camera_info "
                                       "pair (left.yaml, right.yaml) or BoofCV stereo.yaml. Without it, pairs are "
                                       "taken as rectified."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("save-disparity"),
                        QStringLiteral("Save the disparity map as a 16-bit PNG, value = round(d x 256), 0 = invalid."),
                        QStringLiteral("PATH")});
    m_parser.addOption({QStringLiteral("save-rectified"),
                        QStringLiteral("Save the rectified pair into DIR as NNNNNN_left.png and NNNNNN_right.png."),
                        QStringLiteral("DIR")});
    m_parser.addOption({QStringLiteral("report"),
                        QStringLiteral("Write one row per frame into FILE.csv or FILE.jsonl: the source, every "
                                       "window's statistics, the three decisions and the timings."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("sweep"),
                        QStringLiteral("Decide every frame again for each value of a decision parameter: "
                                       "threshold=FROM:TO:STEP, rate=FROM:TO:STEP, method=A,B,... or invalid=A,B "
                                       "(repeatable: every combination). Writes a CSV per setting and frame, a "
                                       "summary CSV and a PNG plot next to --report (default sweep.csv)."),
                        QStringLiteral("NAME=VALUES")});
    m_parser.addOption({QStringLiteral("calibrate"),
                        QStringLiteral("Calibrate the stereo camera from the chessboard pairs in DIR (the layouts "
                                       "of dir:PATH) and write --output."),
                        QStringLiteral("DIR")});
    m_parser.addOption({QStringLiteral("board"),
                        QStringLiteral("With --calibrate: the chessboard's inner corners, COLSxROWS (9x6)."),
                        QStringLiteral("COLSxROWS")});
    m_parser.addOption({QStringLiteral("square"),
                        QStringLiteral("With --calibrate: the side of one square in metres (0.025)."),
                        QStringLiteral("METRES")});
    m_parser.addOption({QStringLiteral("output"),
                        QStringLiteral("With --calibrate: the calibration file to write (OpenCV YAML)."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("ros-output"),
                        QStringLiteral("With --calibrate: also write left.yaml and right.yaml (ROS camera_info) "
                                       "into DIR."),
                        QStringLiteral("DIR")});
    m_parser.addOption({QStringLiteral("udp"),
                        QStringLiteral("Send one JSON datagram per frame (the suggestion, raw and held, per-window "
                                       "fraction and mean, latency) to HOST:PORT. Only sends; listens on no port."),
                        QStringLiteral("HOST:PORT")});
    m_parser.addOption({QStringLiteral("hold-frames"),
                        QStringLiteral("A new direction must come this many frames in a row before the suggestion "
                                       "changes (0: at once)."),
                        QStringLiteral("K")});
    m_parser.addOption({QStringLiteral("hold-ms"),
                        QStringLiteral("A new direction must last this many milliseconds before the suggestion "
                                       "changes (0: at once)."),
                        QStringLiteral("D")});
    m_parser.addOption({QStringLiteral("stale-ms"),
                        QStringLiteral("Watchdog: with no fresh result for this many milliseconds the suggestion "
                                       "becomes stop, with why (0: off)."),
                        QStringLiteral("X")});
    m_parser.addOption({QStringLiteral("profile"),
                        QStringLiteral("Start from the settings of a profile (JSON saved by the tuning panel, or a "
                                       "Point Grey Triclops .cal file's stored stereo settings); options given on "
                                       "the command line override it."),
                        QStringLiteral("FILE")});
    m_parser.addOption({QStringLiteral("log-rules"),
                        QStringLiteral("Logging filter rules, e.g. \"stereoavoid.*.debug=true\"."),
                        QStringLiteral("RULES")});

    // Options that QGuiApplication takes for itself (-platform offscreen, -style, ...). The
    // command line is read before any application object exists, so they must be known here.
    for (const char *name : {"platform", "platformpluginpath", "platformtheme", "plugin", "display",
                             "geometry", "qwindowgeometry", "qwindowicon", "qwindowtitle", "style",
                             "stylesheet", "session", "name", "title", "visual"}) {
        QCommandLineOption option(QString::fromLatin1(name), QStringLiteral("Qt option"), QStringLiteral("VALUE"));
        option.setFlags(QCommandLineOption::HiddenFromHelp);
        m_parser.addOption(option);
    }
    for (const char *name : {"reverse", "widgetcount", "nograb", "dograb", "sync"}) {
        QCommandLineOption option(QString::fromLatin1(name), QStringLiteral("Qt option"));
        option.setFlags(QCommandLineOption::HiddenFromHelp);
        m_parser.addOption(option);
    }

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
    m_badInput = false;
    if (!m_parser.parse(arguments)) {
        m_error = m_parser.errorText();
        return Outcome::BadUsage;
    }
    if (m_parser.isSet(QStringLiteral("help")))
        return Outcome::ShowHelp;
    if (m_parser.isSet(QStringLiteral("version")))
        return Outcome::ShowVersion;
    if (!m_parser.positionalArguments().isEmpty()) {
        m_error = QStringLiteral("unexpected argument '%1' (options start with --; see --help)")
                      .arg(m_parser.positionalArguments().constFirst());
        return Outcome::BadUsage;
    }

    if (m_parser.isSet(QStringLiteral("profile"))) {
        // The profile first, so that what the command line gives goes on top of it.
        const QString path = m_parser.value(QStringLiteral("profile"));
        if (path.endsWith(QLatin1String(".cal"), Qt::CaseInsensitive)) {
            auto triclops = readTriclopsCalibration(path.toStdString());
            if (!triclops) {
                m_error = QString::fromStdString(triclops.error());
                m_badInput = true;
                return Outcome::BadUsage;
            }
            m_options.settings = triclopsProfile(*triclops, m_options.settings, 640);
        } else {
            auto loaded = loadProfile(path, m_options.settings);
            if (!loaded) {
                m_error = QString::fromStdString(loaded.error());
                m_badInput = true;
                return Outcome::BadUsage;
            }
            m_options.settings = *loaded;
        }
    }
    for (const ParameterSpec &spec : parameterTable()) {
        const QString name = qs(spec.key);
        if (!m_parser.isSet(name))
            continue;
        const QStringList values = m_parser.values(name);
        if (values.size() > 1) {
            m_error = QStringLiteral("--%1 is given %2 times; give it once").arg(name).arg(values.size());
            return Outcome::BadUsage;
        }
        QString value = values.constFirst();
        if (spec.key == "threshold" && value.endsWith(QLatin1Char('m'))) {
            // T as a distance; it becomes pixels once the calibration is known.
            bool ok = false;
            const double metres = value.chopped(1).toDouble(&ok);
            if (!ok || !(metres > 0.0) || !std::isfinite(metres)) {
                m_error = QStringLiteral("--threshold: '%1' is not a distance; allowed: pixels (120) or metres "
                                         "greater than 0 (0.5m)")
                              .arg(value);
                return Outcome::BadUsage;
            }
            m_options.thresholdMetres = metres;
            continue;
        }
        const auto applied = applyParameter(m_options.settings, spec.key, value.toStdString());
        if (!applied) {
            m_error = QStringLiteral("--%1: %2").arg(name, QString::fromStdString(applied.error()));
            return Outcome::BadUsage;
        }
        m_options.givenParameters.emplace_back(spec.key);
    }

    if (auto valid = m_options.settings.matcher.validate(); !valid) {
        m_error = QString::fromStdString(valid.error());
        return Outcome::BadUsage;
    }

    const auto optionalValue = [this](const char *name) -> std::optional<QString> {
        const QString key = QString::fromLatin1(name);
        return m_parser.isSet(key) ? std::optional(m_parser.value(key)) : std::nullopt;
    };
    m_options.disparityFile = optionalValue("disparity");
    m_options.leftFile = optionalValue("left");
    m_options.rightFile = optionalValue("right");
    m_options.calibrationFile = optionalValue("calibration");
    m_options.saveDisparity = m_parser.value(QStringLiteral("save-disparity"));
    m_options.saveRectifiedDir = m_parser.value(QStringLiteral("save-rectified"));
    m_options.sourceSpec = optionalValue("source");
    m_options.recordDir = m_parser.value(QStringLiteral("record"));
    m_options.loop = m_parser.isSet(QStringLiteral("loop"));
    m_options.swapLeftRight = m_parser.isSet(QStringLiteral("swap-left-right"));
    if (m_parser.isSet(QStringLiteral("frames"))) {
        bool ok = false;
        m_options.frames = m_parser.value(QStringLiteral("frames")).toLongLong(&ok);
        if (!ok || m_options.frames < 1) {
            m_error = QStringLiteral("--frames: '%1' is not a whole number of frames; allowed: 1 or more")
                          .arg(m_parser.value(QStringLiteral("frames")));
            return Outcome::BadUsage;
        }
    }
    if (m_parser.isSet(QStringLiteral("fps"))) {
        bool ok = false;
        m_options.framesPerSecond = m_parser.value(QStringLiteral("fps")).toDouble(&ok);
        if (!ok || !(m_options.framesPerSecond >= 0.0) || m_options.framesPerSecond > 1000.0) {
            m_error = QStringLiteral("--fps: '%1' is out of range; allowed: a number from 0 to 1000")
                          .arg(m_parser.value(QStringLiteral("fps")));
            return Outcome::BadUsage;
        }
    }
    if (m_options.leftFile.has_value() != m_options.rightFile.has_value()) {
        m_error = m_options.leftFile ? QStringLiteral("--left needs --right: a stereo pair is two images")
                                     : QStringLiteral("--right needs --left: a stereo pair is two images");
        return Outcome::BadUsage;
    }
    if (int(m_options.disparityFile.has_value()) + int(m_options.leftFile.has_value())
            + int(m_options.sourceSpec.has_value()) > 1) {
        m_error = QStringLiteral("--source, --left/--right and --disparity are different sources; give exactly one");
        return Outcome::BadUsage;
    }
    if (m_options.disparityFile
        && (m_options.calibrationFile || !m_options.saveRectifiedDir.isEmpty() || !m_options.recordDir.isEmpty())) {
        m_error = QStringLiteral("--disparity decides on a given map: --calibration, --save-rectified and --record "
                                 "need stereo pairs");
        return Outcome::BadUsage;
    }
    if (m_options.thresholdMetres && m_options.disparityFile) {
        m_error = QStringLiteral("--threshold in metres needs a calibration to become pixels; a map given with "
                                 "--disparity has none");
        return Outcome::BadUsage;
    }

    for (const QString &text : m_parser.values(QStringLiteral("sweep"))) {
        auto axis = parseSweepAxis(text.toStdString());
        if (!axis) {
            m_error = QString::fromStdString(axis.error());
            return Outcome::BadUsage;
        }
        m_options.sweeps.push_back(std::move(*axis));
    }
    m_options.screenshotDir = m_parser.value(QStringLiteral("screenshot"));
    m_options.reportFile = m_parser.value(QStringLiteral("report"));
    if (!m_options.reportFile.isEmpty() && !m_options.reportFile.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive)
        && !m_options.reportFile.endsWith(QLatin1String(".jsonl"), Qt::CaseInsensitive)) {
        m_error = QStringLiteral("--report: '%1' is neither FILE.csv nor FILE.jsonl").arg(m_options.reportFile);
        return Outcome::BadUsage;
    }
    if (m_parser.isSet(QStringLiteral("headless")) && m_parser.isSet(QStringLiteral("screenshot"))) {
        m_error = QStringLiteral("--headless and --screenshot are two modes; give one");
        return Outcome::BadUsage;
    }
    if (m_parser.isSet(QStringLiteral("screenshot")) && m_options.disparityFile) {
        m_error = QStringLiteral("--screenshot runs the operator window on stereo pairs; --disparity needs --headless");
        return Outcome::BadUsage;
    }
    const auto wholeNumber = [this](const char *name, long long maximum, long long &target) {
        const QString key = QString::fromLatin1(name);
        if (!m_parser.isSet(key))
            return true;
        bool ok = false;
        target = m_parser.value(key).toLongLong(&ok);
        if (!ok || target < 0 || target > maximum) {
            m_error = QStringLiteral("--%1: '%2' is out of range; allowed: a whole number from 0 to %3")
                          .arg(key, m_parser.value(key))
                          .arg(maximum);
            return false;
        }
        return true;
    };
    long long holdFrames = 0;
    if (!wholeNumber("hold-frames", 1000, holdFrames) || !wholeNumber("hold-ms", 60000, m_options.holdMs)
        || !wholeNumber("stale-ms", 60000, m_options.staleMs))
        return Outcome::BadUsage;
    m_options.holdFrames = static_cast<int>(holdFrames);
    m_options.udpTarget = m_parser.value(QStringLiteral("udp"));
    if (m_parser.isSet(QStringLiteral("calibrate"))) {
        m_options.calibrate.folder = m_parser.value(QStringLiteral("calibrate"));
        m_options.calibrate.board = m_parser.value(QStringLiteral("board"));
        m_options.calibrate.square = m_parser.isSet(QStringLiteral("square"))
            ? m_parser.value(QStringLiteral("square")).toDouble()
            : 0.0;
        m_options.calibrate.output = m_parser.value(QStringLiteral("output"));
        m_options.calibrate.rosOutput = m_parser.value(QStringLiteral("ros-output"));
        if (m_options.calibrate.board.isEmpty()) {
            m_error = QStringLiteral("--calibrate needs --board COLSxROWS (inner corners, as in 9x6)");
            return Outcome::BadUsage;
        }
        if (!m_parser.isSet(QStringLiteral("square"))) {
            m_error = QStringLiteral("--calibrate needs --square METRES (the side of one square, as in 0.025)");
            return Outcome::BadUsage;
        }
        m_options.mode = RunOptions::Mode::Calibrate;
        return Outcome::Run;
    }
    if (!m_options.sweeps.empty() && m_parser.isSet(QStringLiteral("screenshot"))) {
        m_error = QStringLiteral("--sweep runs without a window; it cannot be combined with --screenshot");
        return Outcome::BadUsage;
    }
    m_options.mode = m_parser.isSet(QStringLiteral("headless")) || !m_options.sweeps.empty() ? RunOptions::Mode::Headless
                     : m_parser.isSet(QStringLiteral("screenshot")) ? RunOptions::Mode::Screenshot
                                                                    : RunOptions::Mode::Gui;
    m_options.logRules = m_parser.value(QStringLiteral("log-rules"));
    return Outcome::Run;
}

} // namespace stereoavoid
