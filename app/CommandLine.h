#pragma once

#include "app/CalibrateRun.h"
#include "core/settings/ParameterSweep.h"
#include "core/settings/Settings.h"
#include "core/teleop/SuggestionLink.h"

#include <QCommandLineParser>
#include <QSize>
#include <QString>
#include <QStringList>

#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// What the command line asks for.
struct RunOptions {
    enum class Mode { Gui, Headless, Screenshot, Calibrate, ListCameras, Evaluate };
    Mode mode = Mode::Gui;
    Settings settings; // settings.camera: the profile's camera settings, then --exposure, --gain, ...
    std::vector<std::string> givenParameters; // table keys set on the command line
    std::optional<QString> profileFile;       // --profile
    std::optional<QString> disparityFile; // --disparity
    std::optional<QString> leftFile;      // --left / --right: a stereo pair
    std::optional<QString> rightFile;
    std::optional<QString> calibrationFile;
    std::optional<QString> sourceSpec;     // --source SPEC
    long long frames = -1;                 // --frames N; < 0: all
    QString recordDir;
    bool loop = false;
    double framesPerSecond = -1.0;         // --fps; < 0: the source's own pace
    bool swapLeftRight = false;
    std::optional<double> thresholdMetres; // --threshold given as "0.5m"
    QString screenshotDir;  // --screenshot DIR
    std::optional<QSize> windowSize; // --window-size WxH
    enum class ScreenshotView { Main, Teleop };
    ScreenshotView screenshotView = ScreenshotView::Main; // --screenshot-view
    CalibrateOptions calibrate; // --calibrate DIR --board --square --output
    QString reportFile;     // --report FILE.csv or FILE.jsonl
    QString udpTarget;             // --udp HOST:PORT
    // --hold-frames K, --hold-ms D, --stale-ms X: each only when given.
    std::optional<int> holdFrames;
    std::optional<long long> holdMs;
    std::optional<long long> staleMs;
    std::vector<SweepAxis> sweeps; // --sweep NAME=..., repeatable; implies a run without a window
    QStringList evaluateCourses;   // --evaluate COURSE, repeatable
    QString saveDisparity;
    QString saveDecisionMap; // --save-decision-map: the map after the fill of SPEC 4d
    QString saveRectifiedDir;
    QString logRules;

    bool hasPair() const { return leftFile.has_value(); }
    // The hold and the watchdog the command line gives, over `base` (defaults, or the last run's).
    TeleopOptions teleop(TeleopOptions base = {}) const;
};

// A profile (JSON of the tuning panel, or a Triclops .cal) over `base`: the keys it has replace
// those of `base`.
std::expected<Settings, std::string> loadProfileOnto(const QString &path, const Settings &base);

// The stereo-avoid command line, built from the parameter table so that option names, ranges
// and help are the same as in profiles and the tuning panel, and from a table of its own options
// (sources, modes, outputs). It is read before any application object exists, so that a bad
// option or a headless run never needs a display.
class CommandLine
{
public:
    enum class Outcome { Run, ShowHelp, ShowVersion, BadUsage };

    CommandLine();

    Outcome parse(const QStringList &arguments);
    const RunOptions &options() const { return m_options; }
    QString errorText() const { return m_error; }
    // The error is about a file (a profile that cannot be read), not about the options: exit 3.
    bool errorIsBadInput() const { return m_badInput; }
    // Needs a QCoreApplication.
    // --help-all adds the Qt options the window reads.
    QString helpText() const;

private:
    QCommandLineParser m_parser;
    RunOptions m_options;
    QString m_error;
    bool m_badInput = false;
    bool m_helpAll = false;
};

} // namespace stereoavoid
