#include "app/CommandLine.h"
#include "app/ExitCode.h"
#include "app/GuiStart.h"
#include "app/HeadlessRun.h"
#include "app/ScreenshotRun.h"
#include "core/base/Version.h"
#include "core/capture/CameraList.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"
#include "ui/SweepPlot.h"
#include "ui/UiSettings.h"

#include <QApplication>
#include <QCoreApplication>
#include <QGuiApplication>
#include <QSettings>
#include <QStatusBar>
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

int runGui(const RunOptions &options, QTextStream &err)
{
    // What the command line gets wrong ends the run here, as in the other modes.
    const auto refuse = [&err](const StartFailure &failure) {
        err << "stereo-avoid: " << QString::fromStdString(failure.message) << Qt::endl;
        return failure.exitCode;
    };
    const StartingSettings start = startingSettings(options, QSettings().value(UiSettings::kLastSettings).toString());
    Pipeline pipeline;
    MainWindow window(pipeline, start.settings);
    if (auto started = startSource(window, pipeline, options, false); !started) {
        if (!started.error().sourceUnavailable)
            return refuse(started.error());
        // A source that cannot be had (no camera, a missing file) is said in the window, which
        // stays open for the operator to choose another.
        window.sourcePanel()->setMessage(QString::fromStdString(started.error().message), true);
    }
    // Outputs the window cannot offer again later: refused at once.
    const auto writeFailed = [&window](const QString &message) {
        window.sourcePanel()->setMessage(message, true);
        window.statusBar()->showMessage(message, 10000);
    };
    if (auto outputs = startOutputs(window, pipeline, options, writeFailed); !outputs)
        return refuse(outputs.error());
    if (!start.note.isEmpty())
        window.statusBar()->showMessage(start.note, 10000);
    window.show();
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

    // Lists what is plugged in and ends: no application object, no display.
    if (options.mode == RunOptions::Mode::ListCameras) {
        const CameraSearch search = listCameras();
        for (const std::string &problem : search.problems)
            err << "stereo-avoid: " << QString::fromStdString(problem) << Qt::endl;
        if (search.cameras.empty())
            out << "no camera found" << Qt::endl;
        for (const CameraListing &camera : search.cameras)
            out << QString::fromStdString(formatCameraListing(camera)) << Qt::endl;
        return ExitDone;
    }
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
    // What the command line gets wrong for a window is said before any display is needed.
    if (auto checked = checkForWindow(options); !checked) {
        err << "stereo-avoid: " << QString::fromStdString(checked.error().message) << Qt::endl;
        return checked.error().exitCode;
    }
    QApplication app(argc, argv);
    setApplicationInfo();
    if (options.mode == RunOptions::Mode::Screenshot)
        return runScreenshots(options, out, err);
    return runGui(options, err);
}
