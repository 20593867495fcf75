#include "app/ScreenshotRun.h"

#include "app/ExitCode.h"
#include "app/GuiStart.h"
#include "app/SourceEndWatch.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"
#include "ui/TeleopView.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QRegularExpression>

namespace stereoavoid {

namespace {

// A file name part from a frame's origin: "chair01_left" from ".../chair01_left.jpg".
QString originName(const std::string &origin)
{
    QString name = QFileInfo(QString::fromStdString(origin)).completeBaseName();
    name.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9_.-]+")), QStringLiteral("_"));
    return name.isEmpty() ? QStringLiteral("frame") : name;
}

} // namespace

int runScreenshots(const RunOptions &options, QTextStream &out, QTextStream &err)
{
    if (!QDir().mkpath(options.screenshotDir)) {
        err << "stereo-avoid: " << options.screenshotDir << ": cannot create the folder" << Qt::endl;
        return ExitBadInput;
    }

    // Defaults, profile and command line, never the last run's settings: the same pictures on
    // every machine.
    Pipeline pipeline;
    MainWindow window(pipeline, options.settings);
    window.setRenderEveryResult(true);
    // The same picture whatever the last session's window was; --window-size is applied when
    // the command line's settings are.
    const QSize size = options.windowSize.value_or(QSize(1280, 800));
    window.resize(size);

    int exitCode = ExitDone;
    const auto finish = [&](int code) {
        exitCode = code;
        pipeline.stop();
        QCoreApplication::exit(code);
    };
    const auto say = [&err](const QString &message) { err << "stereo-avoid: " << message << Qt::endl; };
    // As headless: an output that cannot be written ends the run.
    const auto writeFailed = [&](const QString &message) {
        say(message);
        finish(ExitBadInput);
    };
    if (auto started = startFromCommandLine(window, pipeline, options, /*everyFrame*/ true, writeFailed); !started) {
        say(QString::fromStdString(started.error().message));
        return started.error().exitCode;
    }
    // Exactly the asked size in every picture, though a frame's texts may ask for more later.
    window.setFixedSize(window.size());
    window.show();
    QWidget *pictured = &window;
    if (options.screenshotView == RunOptions::ScreenshotView::Teleop) {
        // At the asked size rather than the screen's: the picture is the view an operator's
        // screen of that size shows.
        TeleopView *view = window.openTeleopView();
        view->showNormal();
        view->setGeometry(QRect(QPoint(0, 0), size));
        view->setFixedSize(size);
        pictured = view;
    }

    long long saved = 0;
    QObject::connect(&window, &MainWindow::frameShown, &window, [&](const PipelineResult &result) {
        if (result.decisionOnly || !pipeline.isRunning())
            return;
        const QString path = QDir(options.screenshotDir)
                                 .filePath(QStringLiteral("%1_%2.png")
                                               .arg(result.frame.report.frame, 6, 10, QLatin1Char('0'))
                                               .arg(originName(result.frame.report.source)));
        if (!pictured->grab().save(path)) {
            err << "stereo-avoid: " << path << ": cannot be written" << Qt::endl;
            return finish(ExitBadInput);
        }
        out << path << '\n';
        out.flush();
        if (options.frames >= 0 && ++saved >= options.frames)
            finish(ExitDone);
    });
    // As headless: over files an error ends the run once every frame before it has its picture;
    // a camera's is said and the run goes on.
    const bool live = namesACamera(options);
    QObject::connect(&pipeline, &Pipeline::errorOccurred, &window, [&](const QString &message) {
        if (live && pipeline.isRunning())
            say(message);
    });
    QObject::connect(&pipeline, &Pipeline::recordingStopped, &window, say);
    sayStreamMessages(window.suggestionLink(), err);
    SourceEndWatch sourceEnd(
        pipeline,
        [&](const std::optional<QString> &failure) {
            if (failure)
                say(*failure);
            finish(failure ? ExitBadInput : ExitDone);
        },
        /*errorsEndTheRun*/ !live);
    QCoreApplication::exec();
    pipeline.stop();
    return exitCode;
}

} // namespace stereoavoid
