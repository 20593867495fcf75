#include "app/GuiStart.h"

#include "core/pipeline/Pipeline.h"
#include "core/settings/SettingsCheck.h"
#include "ui/MainWindow.h"
#include "ui/SourcePanel.h"
#include "ui/TeleopPanel.h"

namespace stereoavoid {

std::expected<void, StartFailure> startSource(MainWindow &window, Pipeline &pipeline, const RunOptions &options,
                                              bool everyFrame)
{
    if (options.calibrationFile && !window.loadCalibration(*options.calibrationFile))
        return std::unexpected(StartFailure{ExitBadInput, options.calibrationFile->toStdString() + ": the calibration cannot be used"});

    SourceChoice choice;
    choice.loop = options.loop;
    choice.framesPerSecond = options.framesPerSecond;
    if (everyFrame && choice.framesPerSecond < 0.0)
        choice.framesPerSecond = 0.0; // an offline run takes frames as fast as they are processed
    if (options.hasPair()) {
        choice.left = *options.leftFile;
        choice.right = *options.rightFile;
    } else {
        choice.spec = options.sourceSpec.value_or(QStringLiteral("sample"));
    }
    if (everyFrame)
        pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
    if (!window.openSource(choice))
        return std::unexpected(StartFailure{ExitBadInput, window.sourcePanel()->lastMessage().toStdString()});

    // Given on the command line, the hold and the watchdog replace the ones the window remembers;
    // the stream starts only when asked for.
    if (options.holdFrames > 0 || options.holdMs > 0 || options.staleMs > 0)
        window.teleopPanel()->setOptions(TeleopOptions{StabilizerOptions{options.holdFrames, options.holdMs}, options.staleMs});
    if (!options.udpTarget.isEmpty() && !window.teleopPanel()->startStreaming(options.udpTarget))
        return std::unexpected(StartFailure{ExitBadUsage, "--udp: " + window.teleopPanel()->lastError().toStdString()});

    if (options.thresholdMetres) {
        if (!window.calibration())
            return std::unexpected(StartFailure{ExitBadUsage, "--threshold in metres needs a calibration (--calibration) to become pixels"});
        Settings s = window.settings();
        s.decision.threshold = window.calibration()->disparityAt(*options.thresholdMetres);
        if (auto reachable = checkReachable(s, 0); !reachable)
            return std::unexpected(StartFailure{ExitBadUsage, reachable.error()});
        window.applySettings(s);
    }
    return {};
}

} // namespace stereoavoid
