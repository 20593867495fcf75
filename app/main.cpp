#include "app/CommandLine.h"
#include "app/ExitCode.h"
#include "app/EvaluateRun.h"
#include "app/GuiStart.h"
#include "app/HeadlessRun.h"
#include "app/ScreenshotRun.h"
#include "app/WindowRun.h"
#include "core/base/Version.h"
#include "core/capture/CameraList.h"
#include "ui/CourseView.h"
#include "ui/SweepPlot.h"
#include "ui/UiSettings.h"

#include <QApplication>
#include <QCoreApplication>
#include <QGuiApplication>
#include <QSettings>
#include <QLoggingCategory>
#include <QTextStream>


using namespace stereoavoid;

namespace {

// An evaluation's picture of one course: each method's path in its colour, collisions marked.
bool drawEvaluatedCourse(const Course &course, const std::vector<CourseRun> &runs, const QString &path)
{
    CourseScene scene;
    scene.course = course;
    scene.caption = QStringLiteral("%1: the path of each method (red crosses: collisions)")
                        .arg(QString::fromStdString(course.name));
    for (const CourseRun &run : runs) {
        const SimRunResults &r = run.results;
        const QString label = QStringLiteral("%1: %2, %3 s, %4 collision(s)")
                                  .arg(QString::fromLatin1(toString(run.method).data()),
                                       r.reached ? QStringLiteral("reached the goal") : QStringLiteral("not reached"),
                                       QString::number(r.timeS, 'f', 1))
                                  .arg(r.collisions);
        scene.tracks.push_back({label, methodColor(run.method), run.path, run.collisionPoses});
    }
    return renderCourseMap(scene).save(path);
}

void setApplicationInfo()
{
    QCoreApplication::setApplicationName(QString::fromLatin1(kApplicationName));
    QCoreApplication::setApplicationVersion(QString::fromLatin1(kVersion));
    QCoreApplication::setOrganizationName(QStringLiteral("StereoAvoid"));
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
    // An evaluation draws its courses, which needs fonts but never a display.
    if (options.mode == RunOptions::Mode::Evaluate) {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
            qputenv("QT_QPA_PLATFORM", "offscreen");
        const QGuiApplication app(argc, argv);
        setApplicationInfo();
        return runEvaluation(options, out, err, &drawEvaluatedCourse);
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
    return runWindow(options, err, QSettings().value(UiSettings::kLastSettings).toString());
}
