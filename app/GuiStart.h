#pragma once

#include "app/CommandLine.h"
#include "app/ExitCode.h"

#include <expected>
#include <string>

namespace stereoavoid {

class MainWindow;
class Pipeline;

// Why what the command line names could not be started: the exit code of its kind (bad usage or
// bad input) and the message.
struct StartFailure {
    int exitCode = ExitBadInput;
    std::string message;
};

// Opens what the command line names (a pair, --source, or the sample) in the window, with the
// command line's calibration and T in metres. `everyFrame`: an offline run that must see every
// frame of a file source.
std::expected<void, StartFailure> startSource(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                              bool everyFrame);

} // namespace stereoavoid
