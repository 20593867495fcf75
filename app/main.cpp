#include "app/CommandLine.h"
#include "app/ExitCode.h"
#include "app/GuiStart.h"
#include "app/HeadlessRun.h"
#include "app/ScreenshotRun.h"
#include "core/base/Version.h"
#include "core/settings/ParameterTable.h"
#include "core/settings/SettingsJson.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"
#include "ui/SweepPlot.h"
#include "ui/UiSettings.h"

#include <QApplication>
#include <QCoreApplication>
#include <QGuiApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSettings>
#include <QLoggingCategory>
#include <QTextStream>

#include <memory>

using namespace stereoavoid;

namespace {

void setApplicationInfo()
{
    QCoreApplication::setApplicationName(QString::fromLatin1(kApplicationName));
    QCoreApplication::setApplicationVersion(QString::fromLatin1(kVersion));
    QCoreApplication::setOrganizationName(QStringLiteral("StereoAvoid"));
}

// The settings of the last session, with what the command line gives on top.
Settings startingSettings(const RunOptions &options)
{
    Settings settings = options.settings;
    const QSettings stored;
    const QJsonObject last = QJsonDocument::fromJson(stored.value(UiSettings::kLastSettings).toString().toUtf8()).object();
    if (auto restored = settingsFromJson(last); !last.isEmpty() && restored) {
        settings = *restored;
        for (const std::string &key : options.givenParameters) {
            const ParameterSpec *spec = findParameter(key);
            spec->write(settings, spec->read(options.settings));
        }
    }
    return settings;
}

int runGui(const RunOptions &options)
{
    Pipeline pipeline;
    MainWindow window(pipeline, startingSettings(options));
    window.show();
    if (options.disparityFile) {
        window.sourcePanel()->setMessage(QStringLiteral("--disparity decides on a single map: use it with --headless"), true);
    } else if (auto started = startSource(window, pipeline, options, false); !started) {
        // Reported in the window, which stays open for the operator to choose another source.
        window.sourcePanel()->setMessage(QString::fromStdString(started.error().message), true);
    }
    const int code = QCoreApplication::exec();
    pipeline.stop();
    return code;
}

} // namespace

int main(int argc, char **argv)
{
    QTextStream out(stdout);
    QTextStream err(stderr);

    QStringList arguments;
    for (int i = 0; i < argc; ++i)
        arguments << QString::fromLocal8Bit(argv[i]);

    CommandLine commandLine;
    const CommandLine::Outcome outcome = commandLine.parse(arguments);
    switch (outcome) {
    case CommandLine::Outcome::BadUsage:
        err << "stereo-avoid: " << commandLine.errorText() << Qt::endl;
        return commandLine.errorIsBadInput() ? ExitBadInput : ExitBadUsage;
    case CommandLine::Outcome::ShowVersion:
        out << kApplicationName << ' ' << kVersion << Qt::endl;
        return ExitDone;
    case CommandLine::Outcome::ShowHelp: {
        const QCoreApplication app(argc, argv);
        setApplicationInfo();
        out << commandLine.helpText();
        return ExitDone;
    }
    case CommandLine::Outcome::Run:
        break;
    }

    const RunOptions &options = commandLine.options();
    if (!options.logRules.isEmpty())
        QLoggingCategory::setFilterRules(QString(options.logRules).replace(QLatin1Char(';'), QLatin1Char('\n')));

    if (options.mode == RunOptions::Mode::Calibrate) {
        const QCoreApplication app(argc, argv);
        setApplicationInfo();
        return runCalibration(options.calibrate, out, err);
    }
    // A sweep draws its plot, which needs fonts but never a display.
    if (!options.sweeps.empty()) {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
            qputenv("QT_QPA_PLATFORM", "offscreen");
        const QGuiApplication app(argc, argv);
        setApplicationInfo();
        return runHeadless(options, out, err, [](const std::vector<SweepCount> &counts, const QString &title, const QString &path) {
            return renderSweepPlot(counts, title).save(path);
        });
    }
    // Headless runs never touch a display, so they create no GUI application at all.
    if (options.mode == RunOptions::Mode::Headless) {
        const QCoreApplication app(argc, argv);
        setApplicationInfo();
        return runHeadless(options, out, err);
    }
    QApplication app(argc, argv);
    setApplicationInfo();
    if (options.mode == RunOptions::Mode::Screenshot)
        return runScreenshots(options, out, err);
    return runGui(options);
}
