#pragma once

#include "app/CommandLine.h"
#include "app/SweepOutput.h"

#include <QTextStream>

namespace stereoavoid {

// Runs without a window: one JSON line per frame on `out`, errors as one line on `err`. With
// sweeps, the sweep's files are written and its summary goes to `out` instead; `plot` draws
// the summary's picture. Returns the exit status.
int runHeadless(const RunOptions &options, QTextStream &out, QTextStream &err,
                const SweepOutput::PlotWriter &plot = {});

} // namespace stereoavoid
