#include "app/CommandLine.h"

#include "core/ParameterTable.h"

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
    m_parser.addOption({QStringLiteral("disparity"),
                        QStringLiteral("Decide on a given disparity map (8- or 16-bit PNG/PGM, float PFM) "
                                       "instead of capturing."),
                        QStringLiteral("FILE")});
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
    if (m_options.leftFile.has_value() != m_options.rightFile.has_value()) {
        m_error = m_options.leftFile ? QStringLiteral("--left needs --right: a stereo pair is two images")
                                     : QStringLiteral("--right needs --left: a stereo pair is two images");
        return Outcome::BadUsage;
    }
    if (m_options.disparityFile && m_options.leftFile) {
        m_error = QStringLiteral("--disparity and --left/--right are two sources; give exactly one");
        return Outcome::BadUsage;
    }
    if (m_options.disparityFile && (m_options.calibrationFile || !m_options.saveRectifiedDir.isEmpty())) {
        m_error = QStringLiteral("--disparity decides on a given map: --calibration and --save-rectified need "
                                 "a stereo pair (--left/--right)");
        return Outcome::BadUsage;
    }
    if (m_options.thresholdMetres && !m_options.calibrationFile) {
        m_error = QStringLiteral("--threshold in metres needs a calibration (--calibration) to become pixels");
        return Outcome::BadUsage;
    }

    m_options.mode = m_parser.isSet(QStringLiteral("headless")) ? RunOptions::Mode::Headless
                                                                : RunOptions::Mode::Gui;
    m_options.logRules = m_parser.value(QStringLiteral("log-rules"));
    return Outcome::Run;
}

} // namespace stereoavoid
