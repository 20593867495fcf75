#include "app/GuiStart.h"

#include "app/FrameOutputs.h"
#include "core/calibration/CalibrationReader.h"
#include "core/capture/SourceFactory.h"
#include "core/pipeline/FrameSources.h"
#include "core/pipeline/Pipeline.h"
#include "core/settings/ParameterTable.h"
#include "core/settings/SettingsCheck.h"
#include "core/settings/SettingsJson.h"
#include "core/stereo/Rectifier.h"
#include "ui/MainWindow.h"
#include "ui/SourcePanel.h"
#include "ui/TeleopPanel.h"
#include "core/teleop/SuggestionLink.h"

#include <QJsonDocument>
#include <QLayout>
#include <QJsonObject>

#include <algorithm>
#include <memory>

namespace stereoavoid {

std::expected<void, StartFailure> checkForWindow(const RunOptions &options)
{
    if (options.disparityFile)
        return std::unexpected(StartFailure{ExitBadUsage, "--disparity decides on a single map: use it with --headless"});
    if (options.sourceSpec) {
        if (auto checked = checkFrameSourceSpec(options.sourceSpec->toStdString()); !checked)
            return std::unexpected(StartFailure{ExitBadUsage, checked.error().message});
    }
    return {};
}

StartingSettings startingSettings(const RunOptions &options, const QString &lastRunJson)
{
    const QJsonObject last = QJsonDocument::fromJson(lastRunJson.toUtf8()).object();
    if (last.isEmpty())
        return {options.settings, {}}; // defaults, profile, command line: checked by the command line
    auto restored = settingsFromJson(last);
    if (!restored)
        return {options.settings, QStringLiteral("the last run's settings were not used: %1").arg(QString::fromStdString(restored.error()))};
    Settings settings = *restored;
    settings.camera = options.settings.camera; // a run's camera settings are the profile's and the options', never the last run's
    if (options.profileFile) {
        auto profiled = loadProfileOnto(*options.profileFile, settings);
        if (!profiled) // read once already by the command line: it changed since
            return {options.settings, QString::fromStdString(profiled.error())};
        settings = *profiled;
    }
    for (const std::string &key : options.givenParameters) {
        const ParameterSpec *spec = findParameter(key);
        spec->write(settings, spec->read(options.settings));
    }
    // The last run's values may not fit what is given now (a smaller search range, a narrower band).
    if (auto valid = settings.matcher.validate(); !valid)
        return {options.settings, QStringLiteral("the last run's settings were not used: %1").arg(QString::fromStdString(valid.error()))};
    if (auto reachable = checkReachable(settings, 0); !reachable && !options.thresholdMetres)
        return {options.settings, QStringLiteral("the last run's settings were not used: %1").arg(QString::fromStdString(reachable.error()))};
    return {settings, {}};
}

bool namesACamera(const RunOptions &options)
{
    const QString spec = options.hasPair() ? QString() : options.sourceSpec.value_or(QStringLiteral("sample"));
    return spec.startsWith(QLatin1String("dc1394")) || spec.startsWith(QLatin1String("v4l2:"));
}

namespace {

StartFailure failure(int exitCode, const std::string &message) { return StartFailure{exitCode, message}; }

std::expected<void, StartFailure> startOutputs(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                               std::function<void(const QString &)> writeFailed)
{
    auto opened = FrameOutputs::open(options, options.frames != 1 && !options.hasPair());
    if (!opened)
        return std::unexpected(failure(ExitBadInput, opened.error()));
    if (opened->isEmpty())
        return {};
    auto outputs = std::make_shared<FrameOutputs>(std::move(*opened));
    QObject::connect(&pipeline, &Pipeline::resultReady, &window,
                     [outputs, writeFailed = std::move(writeFailed)](const PipelineResult &result) mutable {
                         if (result.decisionOnly || !outputs)
                             return;
                         if (auto written = outputs->write(result.frame); !written) {
                             outputs.reset(); // one message, not one per frame
                             writeFailed(QString::fromStdString(written.error()));
                         }
                     });
    return {};
}

} // namespace

std::expected<void, StartFailure> startFromCommandLine(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                                       bool everyFrame, std::function<void(const QString &)> writeFailed)
{
    if (auto checked = checkForWindow(options); !checked)
        return checked;
    if (options.windowSize) {
        // Smaller than its layout allows, the window would silently be larger than asked.
        window.layout()->activate(); // the least size its docks and toolbar leave
        const QSize least = window.layout()->totalMinimumSize().expandedTo(window.minimumSize());
        if (least.width() > options.windowSize->width() || least.height() > options.windowSize->height())
            return std::unexpected(StartFailure{
                ExitBadUsage, QStringLiteral("--window-size: %1x%2 is smaller than the operator window can be (%3x%4)")
                                  .arg(options.windowSize->width())
                                  .arg(options.windowSize->height())
                                  .arg(std::max(least.width(), options.windowSize->width()))
                                  .arg(std::max(least.height(), options.windowSize->height()))
                                  .toStdString()});
        window.resize(*options.windowSize);
    }
    // Read first, so that the source's own calibration is not used instead, but said after the
    // source's problems, as headless says them.
    std::optional<std::expected<StereoCalibration, std::string>> given;
    if (options.calibrationFile) {
        given = readCalibration(options.calibrationFile->toStdString());
        window.setChosenCalibration(*given ? std::optional(**given) : std::nullopt, *options.calibrationFile);
    }

    SourceChoice choice;
    choice.loop = options.loop;
    choice.framesPerSecond = options.framesPerSecond;
    choice.swapLeftRight = options.swapLeftRight;
    if (everyFrame && choice.framesPerSecond < 0.0)
        choice.framesPerSecond = 0.0; // an offline run takes frames as fast as they are processed
    if (options.hasPair()) {
        choice.left = *options.leftFile;
        choice.right = *options.rightFile;
    } else {
        choice.spec = options.sourceSpec.value_or(QStringLiteral("sample"));
    }
    // Files can wait for the processing, so that a report or saved maps hold every frame; a
    // camera cannot, and its newest frame always wins.
    const bool everyFrameWritten = !options.reportFile.isEmpty() || !options.saveDisparity.isEmpty()
        || !options.saveDecisionMap.isEmpty()
        || !options.saveRectifiedDir.isEmpty();
    if (everyFrame || (everyFrameWritten && !namesACamera(options)))
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
    pipeline.setFrameLimit(options.frames);
    // No frame is taken until everything is in place: the recording and the outputs hold the first.
    pipeline.pause();
    if (!window.openSource(choice)) {
        const SourceError &why = window.lastOpenFailure();
        return std::unexpected(failure(why.kind == SourceError::Kind::BadSpec ? ExitBadUsage : ExitBadInput, why.message));
    }
    if (given && !*given)
        return std::unexpected(failure(ExitBadInput, given->error()));

    Settings settings = window.settings();
    if (options.thresholdMetres) {
        if (!window.calibration())
            return std::unexpected(failure(ExitBadUsage, "--threshold in metres needs a calibration (--calibration) to become pixels"));
        settings.decision.threshold = disparityAtDownscale(*window.calibration(), *options.thresholdMetres, settings.downscale);
    }
    if (auto ground = checkGround(settings, window.calibration().has_value(), window.sourceMount()); !ground)
        return std::unexpected(failure(ExitBadUsage, ground.error()));
    if (auto applied = pipeline.setSettings(settings); !applied)
        return std::unexpected(failure(ExitBadUsage, applied.error()));
    window.applySettings(settings);

    if (!options.recordDir.isEmpty()) {
        if (auto started = pipeline.startRecording(options.recordDir); !started)
            return std::unexpected(failure(ExitBadInput, started.error()));
        window.sourcePanel()->setRecording(true);
        window.sourcePanel()->setMessage(QStringLiteral("recording into %1").arg(options.recordDir), false);
    }
    if (auto outputs = startOutputs(window, pipeline, options, std::move(writeFailed)); !outputs)
        return outputs;

    // Given on the command line, the hold and the watchdog replace the ones the window remembers;
    // the stream starts only when asked for.
    window.teleopPanel()->setOptions(options.teleop(window.suggestionLink().options()));
    if (!options.udpTarget.isEmpty() && !window.teleopPanel()->startStreaming(options.udpTarget))
        return std::unexpected(failure(ExitBadUsage, "--udp: " + window.teleopPanel()->lastError().toStdString()));
    pipeline.resume();
    return {};
}

void sayStreamMessages(SuggestionLink &link, QTextStream &err)
{
    // Said only to a robot that listens, as headless says it.
    QObject::connect(&link, &SuggestionLink::watchdogFired, &link, [&err, &link](const QString &why) {
        if (link.isStreaming())
            err << "stereo-avoid: stop: " << why << Qt::endl;
    });
    QObject::connect(&link, &SuggestionLink::streamError, &link,
                     [&err](const QString &message) { err << "stereo-avoid: --udp: " << message << Qt::endl; });
}

} // namespace stereoavoid
