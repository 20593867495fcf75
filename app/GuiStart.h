#pragma once

#include "app/CommandLine.h"
#include "app/ExitCode.h"

#include <QString>
#include <QTextStream>

#include <expected>
#include <functional>
#include <string>

namespace stereoavoid {

class MainWindow;
class Pipeline;
class SuggestionLink;

// Why what the command line names could not be started: the exit code of its kind (bad usage or
// bad input) and the message, both as a headless run gives them.
struct StartFailure {
    int exitCode = ExitBadInput;
    std::string message;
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

// Whether the command line's source is a camera, whose frames cannot wait and whose errors
// (a stall, a reconnection) do not end a run.
bool namesACamera(const RunOptions &options);

// Starts in the window what the command line names, with the checks of a headless run in its
// order and with its messages and exit codes: the source (a pair, --source, or the sample),
// its calibration or --calibration, T in metres, the ground, --record from the first frame,
// the per-frame outputs (--report, --save-disparity, --save-rectified), the hold, the watchdog
// and --udp. `everyFrame`: an offline run that must see every frame of a file source. An output
// that cannot be written later goes to `writeFailed`, once, and the outputs stop.
std::expected<void, StartFailure> startFromCommandLine(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                                       bool everyFrame, std::function<void(const QString &)> writeFailed);

// What a headless run says on stderr about its suggestion stream, said the same way.
void sayStreamMessages(SuggestionLink &link, QTextStream &err);

} // namespace stereoavoid
