#include "app/HeadlessRun.h"

#include "app/ExitCode.h"
#include "app/FrameOutputs.h"
#include "app/SourceEndWatch.h"
#include "core/calibration/CalibrationReader.h"
#include "core/decision/Decision.h"
#include "core/disparity/DisparityReader.h"
#include "core/pipeline/FrameAnalyzer.h"
#include "core/io/FrameReport.h"
#include "core/settings/ParameterTable.h"
#include "core/settings/SettingsCheck.h"
#include "core/pipeline/FrameSources.h"
#include "core/pipeline/Pipeline.h"
#include "core/capture/SourceFactory.h"
#include "core/teleop/SuggestionLink.h"
#include "core/stereo/Rectifier.h"

#include <QEventLoop>
#include <QJsonDocument>

namespace stereoavoid {

namespace {

struct Failure {
    int exitCode;
    QString message;
};

Failure badInput(const std::string &message) { return Failure{ExitBadInput, QString::fromStdString(message)}; }

std::optional<Failure> checkBand(const DecisionParameters &parameters, int height)
{
    if (rowsOfBand(parameters.band, height).count() > 0)
        return std::nullopt;
    const ParameterSpec *band = findParameter("band");
    return Failure{ExitBadUsage, QStringLiteral("--band: %1 selects no whole row of the %2-row map")
                                     .arg(QString::fromStdString(band->format(parameters.band)))
                                     .arg(height)};
}

void printReport(const FrameReport &report, QTextStream &out)
{
    out << QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact) << '\n';
    out.flush();
}

std::expected<std::unique_ptr<SweepOutput>, Failure> openSweep(const RunOptions &options,
                                                               const SweepOutput::PlotWriter &plot, bool calibrated,
                                                               const std::optional<CameraMount> &sourceMount)
{
    if (options.sweeps.empty())
        return std::unique_ptr<SweepOutput>();
    auto settings = expandSweep(options.settings, options.sweeps);
    if (!settings)
        return std::unexpected(Failure{ExitBadUsage, QString::fromStdString(settings.error())});
    for (const SweepSetting &s : *settings) {
        // A sweep over an unreachable T would report every window free for it.
        if (auto reachable = checkReachable(s.settings, 0); !reachable)
            return std::unexpected(Failure{ExitBadUsage, QString::fromStdString("--sweep " + s.label + ": " + reachable.error())});
        if (auto ground = checkGround(s.settings, calibrated, sourceMount); !ground)
            return std::unexpected(Failure{ExitBadUsage, QString::fromStdString("--sweep " + s.label + ": " + ground.error())});
    }
    auto output = SweepOutput::open(options.reportFile, std::move(*settings), plot);
    if (!output)
        return std::unexpected(badInput(output.error()));
    return std::move(*output);
}

std::optional<Failure> finishSweep(SweepOutput &sweep, QTextStream &out)
{
    QStringList lines;
    if (auto finished = sweep.finish(&lines); !finished)
        return badInput(finished.error());
    for (const QString &line : lines)
        out << line << '\n';
    out.flush();
    return std::nullopt;
}

int runOnDisparityMap(const RunOptions &options, QTextStream &out, QTextStream &err, const SweepOutput::PlotWriter &plot)
{
    const auto fail = [&err](const Failure &f) {
        err << "stereo-avoid: " << f.message << Qt::endl;
        return f.exitCode;
    };
    const std::string path = options.disparityFile->toStdString();
    auto map = readDisparityMap(path, options.settings.disparityFileEncoding());
    if (!map)
        return fail(badInput(map.error()));
    const DecisionParameters parameters = options.settings.decisionParameters();
    if (auto bad = checkBand(parameters, map->height()))
        return fail(*bad);

    FrameResult result;
    // A calibration gives the floor's geometry only: the map is already in disparities.
    if (options.calibrationFile) {
        auto calibration = readCalibration(options.calibrationFile->toStdString());
        if (!calibration)
            return fail(badInput(calibration.error()));
        result.floorGeometry = floorGeometryOf(*calibration, {map->width(), map->height()});
    }
    if (auto ground = checkGround(options.settings, result.floorGeometry.has_value(), std::nullopt); !ground)
        return fail(Failure{ExitBadUsage, QString::fromStdString(ground.error())});
    result.disparity = std::move(*map);
    result.report.source = path;
    result = FrameAnalyzer().decideAgain(result, parameters);
    auto outputs = FrameOutputs::open(options, false);
    if (!outputs)
        return fail(badInput(outputs.error()));
    if (auto written = outputs->write(result); !written)
        return fail(badInput(written.error()));
    auto sweep = openSweep(options, plot, result.floorGeometry.has_value(), std::nullopt);
    if (!sweep)
        return fail(sweep.error());
    if (*sweep) {
        if (auto added = (*sweep)->add(result); !added)
            return fail(badInput(added.error()));
        if (auto failed = finishSweep(**sweep, out))
            return fail(*failed);
        return ExitDone;
    }
    printReport(result.report, out);
    return ExitDone;
}

} // namespace

int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err, const SweepOutput::PlotWriter &plot)
{
    const auto fail = [&err](const Failure &f) {
        err << "stereo-avoid: " << f.message << Qt::endl;
        return f.exitCode;
    };
    if (options.disparityFile)
        return runOnDisparityMap(options, out, err, plot);

    SourceOptions sourceOptions;
    sourceOptions.loop = options.loop;
    sourceOptions.framesPerSecond = options.framesPerSecond;
    sourceOptions.swapLeftRight = options.swapLeftRight;
    sourceOptions.calibrationFolder = options.recordDir.toStdString();
    sourceOptions.camera = options.settings.camera; // a pair has none: refused by the command line
    const std::string spec = options.sourceSpec.value_or(QStringLiteral("sample")).toStdString();
    if (isSimSpec(spec) && sourceOptions.framesPerSecond < 0.0)
        sourceOptions.framesPerSecond = 0.0; // offline: simulated time needs no waiting
    auto opened = options.hasPair()
        ? openPairSource(options.leftFile->toStdString(), options.rightFile->toStdString(), sourceOptions)
        : openFrameSource(spec, sourceOptions);
    if (!opened)
        return fail(Failure{opened.error().kind == SourceError::Kind::BadSpec ? int(ExitBadUsage) : int(ExitBadInput),
                            QString::fromStdString(opened.error().message)});
    std::unique_ptr<FrameSource> source = std::move(*opened);

    Settings settings = options.settings;
    std::optional<StereoCalibration> calibration;
    const std::string calibrationFile =
        options.calibrationFile ? options.calibrationFile->toStdString() : source->calibrationFile();
    if (!calibrationFile.empty()) {
        auto read = readCalibration(calibrationFile);
        if (!read)
            return fail(badInput(read.error()));
        if (options.thresholdMetres)
            settings.decision.threshold = disparityAtDownscale(*read, *options.thresholdMetres, settings.downscale);
        calibration = std::move(*read);
    } else if (options.thresholdMetres) {
        return fail(Failure{ExitBadUsage, QStringLiteral("--threshold in metres needs a calibration (--calibration) "
                                                         "to become pixels")});
    }

    const std::optional<CameraMount> sourceMount = source->cameraMount();
    if (auto ground = checkGround(settings, calibration.has_value(), sourceMount); !ground)
        return fail(Failure{ExitBadUsage, QString::fromStdString(ground.error())});

    // The same threaded pipeline as the operator window; over files every frame is reported,
    // from a camera the newest.
    Pipeline pipeline;
    pipeline.setDelivery(source->isLive() ? Pipeline::Delivery::LatestWins : Pipeline::Delivery::EveryFrame);
    if (auto applied = pipeline.setSettings(settings); !applied)
        return fail(Failure{ExitBadUsage, QString::fromStdString(applied.error())});
    pipeline.setCalibration(calibration);
    pipeline.setFrameLimit(options.frames);
    const bool live = source->isLive();
    pipeline.setSource(std::move(source));
    if (!options.recordDir.isEmpty()) {
        if (auto started = pipeline.startRecording(options.recordDir); !started)
            return fail(badInput(started.error()));
    }

    auto outputs = FrameOutputs::open(options, options.frames != 1 && !options.hasPair());
    if (!outputs)
        return fail(badInput(outputs.error()));
    auto sweep = openSweep(options, plot, calibration.has_value(), sourceMount);
    if (!sweep)
        return fail(sweep.error());
    // Hysteresis, the watchdog and the stream, as in the operator window.
    SuggestionLink link;
    link.setMethod(settings.decision.method);
    if (!options.udpTarget.isEmpty()) {
        if (auto started = link.startStreaming(options.udpTarget.toStdString()); !started)
            return fail(Failure{ExitBadUsage, QStringLiteral("--udp: ") + QString::fromStdString(started.error())});
    }
    // Said only to a robot that listens: a run over files without a stream has nobody to stop.
    QObject::connect(&link, &SuggestionLink::watchdogFired, &link, [&err, &link](const QString &why) {
        if (link.isStreaming())
            err << "stereo-avoid: stop: " << why << Qt::endl;
    });
    QObject::connect(&link, &SuggestionLink::streamError, &link,
                     [&err](const QString &message) { err << "stereo-avoid: --udp: " << message << Qt::endl; });
    QEventLoop loop;
    int exitCode = ExitDone;
    long long done = 0;
    const auto finish = [&](int code) {
        exitCode = code;
        pipeline.stop();
        loop.exit(code);
    };
    QObject::connect(&pipeline, &Pipeline::resultReady, &loop, [&](const PipelineResult &result) {
        if (result.decisionOnly || !pipeline.isRunning())
            return;
        if (done == 0) {
            if (auto bad = checkBand(result.frame.report.parameters, result.frame.disparity.height()))
                return finish(fail(*bad));
        }
        if (auto written = outputs->write(result.frame); !written)
            return finish(fail(badInput(written.error())));
        link.feed(result.frame, result.measurements.latencyMs);
        if (*sweep) {
            if (auto added = (*sweep)->add(result.frame); !added)
                return finish(fail(badInput(added.error())));
        } else {
            printReport(result.frame.report, out);
        }
        if (options.frames >= 0 && ++done >= options.frames)
            finish(ExitDone);
    });
    QObject::connect(&pipeline, &Pipeline::errorOccurred, &loop, [&](const QString &message) {
        if (live && pipeline.isRunning())
            err << "stereo-avoid: " << message << Qt::endl; // a camera that stalls or reconnects: keep going
    });
    QObject::connect(&pipeline, &Pipeline::recordingStopped, &loop,
                     [&](const QString &message) { err << "stereo-avoid: " << message << Qt::endl; });
    // Over files an error ends the run, once every frame before it is reported.
    SourceEndWatch sourceEnd(
        pipeline,
        [&](const std::optional<QString> &failure) {
            finish(failure ? fail(Failure{ExitBadInput, *failure}) : int(ExitDone));
        },
        /*errorsEndTheRun*/ !live);
    if (auto set = link.setOptions(options.teleop()); !set)
        return fail(Failure{ExitBadUsage, QStringLiteral("--stale-ms: ") + QString::fromStdString(set.error())});
    pipeline.start();
    loop.exec();
    pipeline.stop();
    if (exitCode == ExitDone && *sweep) {
        if (auto failed = finishSweep(**sweep, out))
            return fail(*failed);
    }
    return exitCode;
}

} // namespace stereoavoid
