#pragma once

#include "app/CommandLine.h"

#include <QTextStream>

namespace stereoavoid {

// The operator window (no mode option) until the operator closes it; returns the exit status.
// What the command line gets wrong ends the run before the window opens, with a headless run's
// message on `err` and its exit code. What later goes wrong with what the command line named
// (a file source's error, an output that cannot be written) is said on `err` and in the window,
// which stays open, and the exit status is then the one a headless run ends with. What the
// operator opens in the window is the operator's: its errors are said in the window only.
// `lastRunJson`: the last run's settings (QSettings), under the command line's.
int runWindow(const RunOptions &options, QTextStream &err, const QString &lastRunJson);

} // namespace stereoavoid
