#include "app/HeadlessRun.h"

#include "app/DisparitySource.h"
#include "app/ExitCode.h"
#include "core/CalibrationReader.h"
#include "core/Decision.h"
#include "core/DisparityWriter.h"
#include "core/FrameAnalyzer.h"
#include "core/FrameReport.h"
#include "core/ParameterTable.h"
#include "core/capture/SessionRecorder.h"
#include "core/capture/SourceFactory.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QJsonDocument>

#include <opencv2/imgcodecs.hpp>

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

// PATH for a single frame; PATH with the frame number before the extension for a sequence.
QString numberedPath(const QString &path, long long frame, bool sequence)
{
    if (!sequence)
        return path;
    const QFileInfo info(path);
    return info.dir().filePath(QStringLiteral("%1_%2.%3")
                                   .arg(info.completeBaseName())
                                   .arg(frame, 6, 10, QLatin1Char('0'))
                                   .arg(info.suffix().isEmpty() ? QStringLiteral("png") : info.suffix()));
}

std::optional<Failure> saveOutputs(const RunOptions &options, const FrameResult &result, const cv::Mat &right,
                                   bool sequence)
{
    const long long frame = result.report.frame;
    if (!options.saveDisparity.isEmpty()) {
        const QString path = numberedPath(options.saveDisparity, frame, sequence);
        if (auto saved = writeDisparityPng(result.disparity, path.toStdString()); !saved)
            return badInput(saved.error());
    }
    if (!options.saveRectifiedDir.isEmpty()) {
        if (!QDir().mkpath(options.saveRectifiedDir))
            return Failure{ExitBadInput, options.saveRectifiedDir + QStringLiteral(": cannot create the folder")};
        const QString stem = QDir(options.saveRectifiedDir).filePath(QStringLiteral("%1").arg(frame, 6, 10, QLatin1Char('0')));
        for (const auto &[suffix, image] : {std::pair{"_left.png", &result.reference}, std::pair{"_right.png", &right}}) {
            const std::string path = (stem + QLatin1String(suffix)).toStdString();
            if (!cv::imwrite(path, *image))
                return badInput(path + ": cannot be written");
        }
    }
    return std::nullopt;
}

int runOnDisparityMap(const RunOptions &options, QTextStream &out, QTextStream &err)
{
    const auto fail = [&err](const Failure &f) {
        err << "stereo-avoid: " << f.message << Qt::endl;
        return f.exitCode;
    };
    auto loaded = loadDisparity(options);
    if (!loaded)
        return fail(badInput(loaded.error()));
    const DecisionParameters parameters = options.settings.decisionParameters();
    if (auto bad = checkBand(parameters, loaded->map.height()))
        return fail(*bad);

    FrameResult result;
    result.disparity = std::move(loaded->map);
    result.report.source = loaded->source;
    result = FrameAnalyzer().decideAgain(result, parameters);
    if (auto failed = saveOutputs(options, result, cv::Mat(), false))
        return fail(*failed);
    printReport(result.report, out);
    return ExitDone;
}

} // namespace

int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err)
{
    const auto fail = [&err](const Failure &f) {
        err << "stereo-avoid: " << f.message << Qt::endl;
        return f.exitCode;
    };
    if (options.disparityFile)
        return runOnDisparityMap(options, out, err);

    SourceOptions sourceOptions;
    sourceOptions.loop = options.loop;
    sourceOptions.framesPerSecond = options.framesPerSecond;
    sourceOptions.swapLeftRight = options.swapLeftRight;
    sourceOptions.calibrationFolder = options.recordDir.toStdString();
    std::unique_ptr<FrameSource> source;
    if (options.hasPair()) {
        source = pairSource(options.leftFile->toStdString(), options.rightFile->toStdString(), sourceOptions);
        if (auto opened = source->open(); !opened)
            return fail(badInput(opened.error()));
    } else {
        auto opened = openSource(options.sourceSpec.value_or(QStringLiteral("sample")).toStdString(), sourceOptions);
        if (!opened)
            return fail(Failure{opened.error().kind == SourceError::Kind::BadSpec ? int(ExitBadUsage) : int(ExitBadInput),
                                QString::fromStdString(opened.error().message)});
        source = std::move(*opened);
    }

    FrameAnalyzer analyzer;
    Settings settings = options.settings;
    const std::string calibrationFile =
        options.calibrationFile ? options.calibrationFile->toStdString() : source->calibrationFile();
    if (!calibrationFile.empty()) {
        auto calibration = readCalibration(calibrationFile);
        if (!calibration)
            return fail(badInput(calibration.error()));
        if (options.thresholdMetres)
            settings.decision.threshold = calibration->disparityAt(*options.thresholdMetres);
        analyzer.setCalibration(std::move(*calibration));
    } else if (options.thresholdMetres) {
        return fail(Failure{ExitBadUsage, QStringLiteral("--threshold in metres needs a calibration (--calibration) "
                                                         "to become pixels")});
    }
    if (auto applied = analyzer.setSettings(settings); !applied)
        return fail(Failure{ExitBadUsage, QString::fromStdString(applied.error())});

    SessionRecorder recorder;
    if (!options.recordDir.isEmpty()) {
        if (auto started = recorder.start(options.recordDir, source->description(), settings, analyzer.calibration());
            !started)
            return fail(badInput(started.error()));
    }

    const bool sequence = options.frames != 1 && !options.hasPair();
    for (long long done = 0; options.frames < 0 || done < options.frames;) {
        auto pair = source->grab(std::chrono::milliseconds(2000));
        if (!pair) {
            if (pair.error().kind == GrabError::Kind::EndOfStream)
                break;
            if (pair.error().kind == GrabError::Kind::Timeout || source->status().state == SourceState::Reconnecting) {
                err << "stereo-avoid: " << QString::fromStdString(pair.error().message) << Qt::endl;
                continue; // a camera that stalls or reconnects: keep waiting
            }
            return fail(badInput(pair.error().message));
        }
        if (recorder.isRecording()) {
            if (auto recorded = recorder.record(*pair); !recorded)
                err << "stereo-avoid: " << QString::fromStdString(recorded.error()) << Qt::endl; // processing goes on
        }
        auto result = analyzer.analyze(*pair);
        if (!result)
            return fail(badInput(result.error()));
        if (done == 0) {
            if (auto bad = checkBand(result->report.parameters, result->disparity.height()))
                return fail(*bad);
        }
        if (auto failed = saveOutputs(options, *result, pair->right, sequence))
            return fail(*failed);
        printReport(result->report, out);
        ++done;
    }
    return ExitDone;
}

} // namespace stereoavoid
