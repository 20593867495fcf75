#include "app/EvaluateRun.h"

#include "core/base/QtText.h"

#include "app/ExitCode.h"
#include "core/io/ReportWriter.h"
#include "core/sim/BundledCourses.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

namespace stereoavoid {

namespace {

QString number(double value, int decimals)
{
    return QString::number(value, 'f', decimals);
}

QJsonObject evaluationJson(const CourseRun &run)
{
    const SimRunResults &r = run.results;
    const DecisionParameters &p = run.settings.decision;
    return QJsonObject{{"course", qs(run.course)},
                       {"method", qs(toString(run.method))},
                       {"matcher", qs(toString(run.settings.matcher.kind))},
                       {"reached", r.reached},
                       {"time_s", r.timeS},
                       {"path_m", r.pathM},
                       {"collisions", r.collisions},
                       {"turns", r.turns},
                       {"rotations", r.rotations},
                       {"stops", r.stops},
                       {"flips_per_min", r.flipsPerMinute},
                       {"threshold", p.threshold},
                       {"rate", p.rate},
                       {"min_known", p.minKnown},
                       {"invalid", qs(toString(p.invalid))},
                       {"ground", qs(toString(p.ground.mode))},
                       {"fill", qs(toString(p.fill.mode))},
                       {"frames", static_cast<qint64>(run.frames)}};
}

QString progressLine(const CourseRun &run, int done, int total)
{
    const SimRunResults &r = run.results;
    return QStringLiteral("evaluate %1/%2: %3 %4: %5 in %6 s, %7 m, %8 collision(s), %9 rotation(s)")
        .arg(done)
        .arg(total)
        .arg(qs(run.course), qs(toString(run.method)),
             r.reached ? QStringLiteral("reached the goal") : QStringLiteral("did not reach the goal"),
             number(r.timeS, 1), number(r.pathM, 2))
        .arg(r.collisions)
        .arg(r.rotations);
}

} // namespace

QStringList evaluationColumns()
{
    return {"course",   "method",    "matcher", "reached",   "time_s", "path_m",    "collisions",
            "turns",    "rotations", "stops",   "flips_per_min", "threshold", "rate", "min_known",
            "invalid",  "ground",    "fill",    "frames"};
}

QStringList evaluationRow(const CourseRun &run)
{
    const SimRunResults &r = run.results;
    const DecisionParameters &p = run.settings.decision;
    return {qs(run.course),
            qs(toString(run.method)),
            qs(toString(run.settings.matcher.kind)),
            r.reached ? QStringLiteral("true") : QStringLiteral("false"),
            number(r.timeS, 1),
            number(r.pathM, 3),
            QString::number(r.collisions),
            QString::number(r.turns),
            QString::number(r.rotations),
            QString::number(r.stops),
            number(r.flipsPerMinute, 2),
            QString::number(p.threshold),
            QString::number(p.rate),
            QString::number(p.minKnown),
            qs(toString(p.invalid)),
            qs(toString(p.ground.mode)),
            qs(toString(p.fill.mode)),
            QString::number(run.frames)};
}

int runEvaluation(const RunOptions &options, QTextStream &out, QTextStream &err, const CourseMapWriter &drawMap)
{
    const auto fail = [&](int code, const QString &message) {
        err << "stereo-avoid: " << message << Qt::endl;
        return code;
    };
    std::vector<Course> courses;
    for (const QString &name : options.evaluateCourses) {
        auto course = loadCourse(name.toStdString());
        if (!course)
            return fail(course.error().kind == SourceError::Kind::BadSpec ? ExitBadUsage : ExitBadInput,
                        QString::fromStdString(course.error().message).replace(QStringLiteral("--source: 'sim:"),
                                                                               QStringLiteral("--evaluate: '")));
        courses.push_back(std::move(*course));
    }

    const QString report = options.reportFile;
    const QString suffix = QFileInfo(report).suffix().toLower();
    if (!report.isEmpty() && suffix != QLatin1String("csv") && suffix != QLatin1String("jsonl"))
        return fail(ExitBadUsage, QStringLiteral("--report: '%1' must end in .csv or .jsonl").arg(report));
    QFile file(report);
    if (!report.isEmpty() && !file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
        return fail(ExitBadInput, QStringLiteral("%1: cannot write: %2").arg(report, file.errorString()));

    EvaluationOptions evaluation;
    evaluation.settings = options.settings;
    evaluation.thresholdMetres = options.thresholdMetres;
    evaluation.hold = options.teleop().hold;
    evaluation.frameLimit = options.frames;
    auto runs = evaluateCourses(courses, evaluation, [&](const CourseRun &run, int done, int total) {
        err << progressLine(run, done, total) << Qt::endl;
    });
    if (!runs)
        return fail(ExitBadInput, QString::fromStdString(runs.error()));

    QTextStream table(&file);
    QTextStream &rows = report.isEmpty() ? out : table;
    const bool json = suffix == QLatin1String("jsonl");
    if (!json) {
        QStringList header = evaluationColumns();
        rows << header.join(QLatin1Char(',')) << '\n';
    }
    for (const CourseRun &run : *runs) {
        if (json) {
            rows << QJsonDocument(evaluationJson(run)).toJson(QJsonDocument::Compact) << '\n';
        } else {
            QStringList fields;
            for (const QString &field : evaluationRow(run))
                fields << csvField(field);
            rows << fields.join(QLatin1Char(',')) << '\n';
        }
    }
    rows.flush();
    if (report.isEmpty() || !drawMap)
        return ExitDone;

    const QFileInfo info(report);
    for (std::size_t c = 0; c < courses.size(); ++c) {
        std::vector<CourseRun> ofCourse(runs->begin() + static_cast<std::ptrdiff_t>(3 * c),
                                        runs->begin() + static_cast<std::ptrdiff_t>(3 * c + 3));
        const QString png = info.dir().filePath(QStringLiteral("%1-%2.png").arg(info.completeBaseName(), qs(courses[c].name)));
        if (!drawMap(courses[c], ofCourse, png))
            return fail(ExitBadInput, QStringLiteral("%1: cannot write the course's picture").arg(png));
        err << "evaluate: " << png << Qt::endl;
    }
    return ExitDone;
}

} // namespace stereoavoid
