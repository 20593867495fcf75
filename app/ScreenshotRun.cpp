#include "app/ScreenshotRun.h"

#include "app/ExitCode.h"
#include "app/GuiStart.h"
#include "app/SourceEndWatch.h"
#include "core/pipeline/Pipeline.h"
#include "ui/MainWindow.h"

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
    window.resize(1280, 800); // the same picture whatever the last session's window was

    auto started = startSource(window, pipeline, options, /*everyFrame*/ true);
    if (!started) {
        err << "stereo-avoid: " << QString::fromStdString(started.error().message) << Qt::endl;
        return started.error().exitCode;
    }
    int exitCode = ExitDone;
    const auto finish = [&](int code) {
        exitCode = code;
        pipeline.stop();
        QCoreApplication::exit(code);
    };
    const auto writeFailed = [&](const QString &message) {
        err << "stereo-avoid: " << message << Qt::endl;
        finish(ExitBadInput);
    };
    if (auto outputs = startOutputs(window, pipeline, options, writeFailed); !outputs) {
        err << "stereo-avoid: " << QString::fromStdString(outputs.error().message) << Qt::endl;
        return outputs.error().exitCode;
    }
    window.show();

    long long saved = 0;
    QObject::connect(&window, &MainWindow::frameShown, &window, [&](const PipelineResult &result) {
        if (result.decisionOnly || !pipeline.isRunning())
            return;
        const QString path = QDir(options.screenshotDir)
                                 .filePath(QStringLiteral("%1_%2.png")
                                               .arg(result.frame.report.frame, 6, 10, QLatin1Char('0'))
                                               .arg(originName(result.frame.report.source)));
        if (!window.grab().save(path)) {
            err << "stereo-avoid: " << path << ": cannot be written" << Qt::endl;
            return finish(ExitBadInput);
        }
        out << path << '\n';
        out.flush();
        if (options.frames >= 0 && ++saved >= options.frames)
            finish(ExitDone);
    });
    QObject::connect(&pipeline, &Pipeline::errorOccurred, &window, [&](const QString &message) {
        err << "stereo-avoid: " << message << Qt::endl;
        finish(ExitBadInput);
    });
    SourceEndWatch sourceEnd(pipeline, [&] { finish(ExitDone); });
    QCoreApplication::exec();
    pipeline.stop();
    return exitCode;
}

} // namespace stereoavoid
