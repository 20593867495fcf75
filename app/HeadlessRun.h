#pragma once

#include "app/CommandLine.h"

#include <QTextStream>

namespace stereoavoid {

// Runs without a window: one JSON line per frame on `out`, errors as one line on `err`.
// Returns the exit status.
int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err);

} // namespace stereoavoid
