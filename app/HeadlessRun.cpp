#include "app/HeadlessRun.h"

#include "app/DisparitySource.h"
#include "app/ExitCode.h"
#include "core/Decision.h"
#include "core/FrameReport.h"
#include "core/ParameterTable.h"

#include <QElapsedTimer>
#include <QJsonDocument>

namespace stereoavoid {

int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err)
{
    auto loaded = loadDisparity(options);
    if (!loaded) {
        err << "stereo-avoid: " << QString::fromStdString(loaded.error()) << Qt::endl;
        return ExitBadInput;
    }

    const DecisionParameters parameters = options.settings.decisionParameters();
    const RowRange rows = rowsOfBand(parameters.band, loaded->map.height());
    if (rows.count() <= 0) {
        const ParameterSpec *band = findParameter("band");
        err << "stereo-avoid: --band: " << QString::fromStdString(band->format(parameters.band))
            << " selects no whole row of the " << loaded->map.height() << "-row map" << Qt::endl;
        return ExitBadUsage;
    }

    QElapsedTimer timer;
    timer.start();
    FrameReport report;
    report.frame = 0;
    report.source = loaded->source;
    report.parameters = parameters;
    report.decision = evaluate(loaded->map, parameters);
    report.timingsMs.emplace_back("decide", static_cast<double>(timer.nsecsElapsed()) / 1e6);

    out << QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact) << '\n';
    out.flush();
    return ExitDone;
}

} // namespace stereoavoid
