#include "app/HeadlessRun.h"

#include "app/DisparitySource.h"
#include "app/ExitCode.h"
#include "core/CalibrationReader.h"
#include "core/Decision.h"
#include "core/DisparityWriter.h"
#include "core/FrameReport.h"
#include "core/ImagePairReader.h"
#include "core/ParameterTable.h"
#include "core/StereoProcessor.h"

#include <QDir>
#include <QElapsedTimer>
#include <QJsonDocument>

#include <opencv2/imgcodecs.hpp>

namespace stereoavoid {

namespace {

struct Failure {
    int exitCode;
    QString message;
};

// A disparity map ready for the decision step, with what made it.
struct PreparedFrame {
    DisparityMap map;
    std::string source;
    std::optional<StereoCalibration> calibration;
    std::vector<std::pair<std::string, double>> timingsMs;
};

Failure badInput(const std::string &message) { return Failure{ExitBadInput, QString::fromStdString(message)}; }

std::expected<void, Failure> saveRectified(const StereoFrame &frame, const QString &dir, long long index)
{
    if (!QDir().mkpath(dir))
        return std::unexpected(Failure{ExitBadInput, dir + QStringLiteral(": cannot create the folder")});
    const QString stem = QDir(dir).filePath(QStringLiteral("%1").arg(index, 6, 10, QLatin1Char('0')));
    for (const auto &[suffix, image] : {std::pair{"_left.png", &frame.rectifiedLeft}, std::pair{"_right.png", &frame.rectifiedRight}}) {
        const std::string path = (stem + QLatin1String(suffix)).toStdString();
        if (!cv::imwrite(path, *image))
            return std::unexpected(badInput(path + ": cannot be written"));
    }
    return {};
}

std::expected<PreparedFrame, Failure> prepareFromPair(const RunOptions &options)
{
    PreparedFrame prepared;
    const std::string leftPath = options.leftFile->toStdString();
    const std::string rightPath = options.rightFile->toStdString();
    auto pair = readImagePair(leftPath, rightPath);
    if (!pair)
        return std::unexpected(badInput(pair.error()));

    StereoProcessor processor;
    if (options.calibrationFile) {
        auto calibration = readCalibration(options.calibrationFile->toStdString());
        if (!calibration)
            return std::unexpected(badInput(calibration.error()));
        prepared.calibration = *calibration;
        processor.setCalibration(std::move(*calibration));
    }
    if (auto applied = processor.setMatcherParameters(options.settings.matcher); !applied)
        return std::unexpected(Failure{ExitBadUsage, QString::fromStdString(applied.error())});

    auto frame = processor.process(pair->left, pair->right);
    if (!frame)
        return std::unexpected(badInput(leftPath + ": " + frame.error()));
    prepared.timingsMs = {{"rectify", frame->rectifyMs}, {"match", frame->matchMs}};

    if (!options.saveRectifiedDir.isEmpty()) {
        if (auto saved = saveRectified(*frame, options.saveRectifiedDir, 0); !saved)
            return std::unexpected(saved.error());
    }
    prepared.map = std::move(frame->disparity);
    prepared.source = leftPath;
    return prepared;
}

std::expected<PreparedFrame, Failure> prepare(const RunOptions &options)
{
    if (options.hasPair())
        return prepareFromPair(options);
    auto loaded = loadDisparity(options);
    if (!loaded)
        return std::unexpected(badInput(loaded.error()));
    return PreparedFrame{std::move(loaded->map), std::move(loaded->source), std::nullopt, {}};
}

} // namespace

int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err)
{
    const auto fail = [&err](const Failure &failure) {
        err << "stereo-avoid: " << failure.message << Qt::endl;
        return failure.exitCode;
    };

    auto prepared = prepare(options);
    if (!prepared)
        return fail(prepared.error());

    DecisionParameters parameters = options.settings.decisionParameters();
    if (options.thresholdMetres)
        parameters.threshold = prepared->calibration->disparityAt(*options.thresholdMetres);

    const RowRange rows = rowsOfBand(parameters.band, prepared->map.height());
    if (rows.count() <= 0) {
        const ParameterSpec *band = findParameter("band");
        return fail(Failure{ExitBadUsage, QStringLiteral("--band: %1 selects no whole row of the %2-row map")
                                              .arg(QString::fromStdString(band->format(parameters.band)))
                                              .arg(prepared->map.height())});
    }

    QElapsedTimer timer;
    timer.start();
    FrameReport report;
    report.frame = 0;
    report.source = prepared->source;
    report.parameters = parameters;
    report.decision = evaluate(prepared->map, parameters);
    report.timingsMs = prepared->timingsMs;
    report.timingsMs.emplace_back("decide", static_cast<double>(timer.nsecsElapsed()) / 1e6);
    report.calibration = prepared->calibration;

    if (!options.saveDisparity.isEmpty()) {
        if (auto saved = writeDisparityPng(prepared->map, options.saveDisparity.toStdString()); !saved)
            return fail(badInput(saved.error()));
    }

    out << QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact) << '\n';
    out.flush();
    return ExitDone;
}

} // namespace stereoavoid
