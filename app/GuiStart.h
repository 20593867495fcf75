#pragma once

#include "app/CommandLine.h"

#include <expected>
#include <string>

namespace stereoavoid {

class MainWindow;
class Pipeline;

// Opens what the command line names (a pair, --source, or the sample) in the window, with the
// command line's calibration and T in metres. `everyFrame`: an offline run that must see every
// frame of a file source.
std::expected<void, std::string> startSource(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                             bool everyFrame);

} // namespace stereoavoid
