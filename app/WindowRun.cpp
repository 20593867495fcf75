#include "app/WindowRun.h"

#include "app/ExitCode.h"
#include "app/GuiStart.h"
#include "app/SourceEndWatch.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"
#include "ui/SourcePanel.h"

#include <QCoreApplication>
#include <QStatusBar>

#include <memory>

namespace stereoavoid {

int runWindow(const RunOptions &options, QTextStream &err, const QString &lastRunJson)
{
    const auto say = [&err](const QString &message) { err << "stereo-avoid: " << message << Qt::endl; };
    const StartingSettings start = startingSettings(options, lastRunJson);
    Pipeline pipeline;
    MainWindow window(pipeline, start.settings);
    int exitCode = ExitDone;
    const auto failed = [&](const QString &message) {
        say(message);
        window.sourcePanel()->setMessage(message, true);
        window.statusBar()->showMessage(message, 10000);
        if (exitCode == ExitDone)
            exitCode = ExitBadInput; // the first, as a headless run ends at it
    };
    if (auto started = startFromCommandLine(window, pipeline, options, false, failed); !started) {
        say(QString::fromStdString(started.error().message));
        return started.error().exitCode;
    }

    // The command line's source, until the operator opens another: a file source's error ends a
    // headless run with its frames before it (here the source pauses there), a camera's is said
    // and the run goes on.
    const bool live = namesACamera(options);
    auto commandLineSource = std::make_unique<SourceEndWatch>(
        pipeline,
        [&](const std::optional<QString> &failure) {
            if (failure)
                failed(*failure);
        },
        /*errorsEndTheRun*/ !live);
    QObject::connect(&pipeline, &Pipeline::errorOccurred, &window, [&](const QString &message) {
        if (!commandLineSource)
            return;
        if (live)
            say(message);
        else
            window.sourcePanel()->setPlaying(false); // paused by the watch, until every frame before it is shown
    });
    QObject::connect(window.sourcePanel(), &SourcePanel::openRequested, &window, [&] { commandLineSource.reset(); });
    QObject::connect(&pipeline, &Pipeline::recordingStopped, &window, [&](const QString &message) {
        if (commandLineSource)
            say(message);
    });
    sayStreamMessages(window.suggestionLink(), err);
    if (!start.note.isEmpty())
        window.statusBar()->showMessage(start.note, 10000);
    window.show();
    const int code = QCoreApplication::exec();
    pipeline.stop();
    return code != ExitDone ? code : exitCode;
}

} // namespace stereoavoid
