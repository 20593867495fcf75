#pragma once

#include "app/CommandLine.h"
#include "app/ExitCode.h"

#include <QString>

#include <expected>
#include <functional>
#include <string>

namespace stereoavoid {

class MainWindow;
class Pipeline;

// Why what the command line names could not be started: the exit code of its kind (bad usage or
// bad input) and the message.
struct StartFailure {
    int exitCode = ExitBadInput;
    std::string message;
    bool sourceUnavailable = false; // no camera, a missing file: the window can offer another source
};

// What the command line gets wrong for a window, found before one opens (exit 2 in every mode):
// a malformed --source, --disparity (a single map is decided with --headless).
std::expected<void, StartFailure> checkForWindow(const RunOptions &options);

// The settings a window starts with (SPEC 5 order): built-in defaults, the last run's settings,
// the profile, the command line's options. Last run's settings that cannot be combined with
// the rest are left out, and `note` says why.
struct StartingSettings {
    Settings settings;
    QString note;
};
StartingSettings startingSettings(const RunOptions &options, const QString &lastRunJson);

// Opens what the command line names (a pair, --source, or the sample) in the window, with the
// command line's calibration, T in metres, swap, frame limit, hold and watchdog, and --record
// from the first frame. `everyFrame`: an offline run that must see every frame of a file source.
std::expected<void, StartFailure> startSource(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                              bool everyFrame);

// The command line's per-frame outputs in the window: --report, --save-disparity and
// --save-rectified for every fresh result. A file that cannot be opened is bad input; one that
// cannot be written later goes to `writeFailed` and the outputs stop.
std::expected<void, StartFailure> startOutputs(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                               std::function<void(const QString &)> writeFailed);

} // namespace stereoavoid
