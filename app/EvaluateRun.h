#pragma once

#include "app/CommandLine.h"
#include "core/pipeline/CourseEvaluation.h"

#include <QString>
#include <QTextStream>

#include <functional>
#include <vector>

namespace stereoavoid {

// Draws one course with the paths of its runs into a PNG at `path` (the window's top-down view).
using CourseMapWriter = std::function<bool(const Course &course, const std::vector<CourseRun> &runs, const QString &path)>;

// --evaluate: every course once per method in closed loop, without a window (SPEC 4c). One row
// per course and method goes into --report (CSV or JSON lines) or, without it, as CSV on `out`;
// beside the report, BASE-COURSE.png shows each course with its methods' paths. A progress line
// per run goes to `err`. Returns the exit status: 2 for an unknown course name, 3 for a course
// file that cannot be read or is wrong.
int runEvaluation(const RunOptions &options, QTextStream &out, QTextStream &err, const CourseMapWriter &drawMap = {});

// The report's columns, in order (SPEC 4c).
QStringList evaluationColumns();
QStringList evaluationRow(const CourseRun &run);

} // namespace stereoavoid
