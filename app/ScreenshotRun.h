#pragma once

#include "app/CommandLine.h"

#include <QTextStream>

namespace stereoavoid {

// --screenshot DIR: the operator window runs on the source and saves one PNG of itself per
// processed frame, NNNNNN_SOURCE.png, then the program exits. Returns the exit status.
int runScreenshots(const RunOptions &options, QTextStream &out, QTextStream &err);

} // namespace stereoavoid
