#include "app/CommandLine.h"
#include "app/DisparitySource.h"
#include "app/ExitCode.h"
#include "app/HeadlessRun.h"
#include "core/Version.h"
#include "ui/MainWindow.h"

#include <QApplication>
#include <QCoreApplication>
#include <QLoggingCategory>
#include <QTextStream>

#include <memory>

using namespace stereoavoid;

namespace {

void setApplicationInfo()
{
    QCoreApplication::setApplicationName(QString::fromLatin1(kApplicationName));
    QCoreApplication::setApplicationVersion(QString::fromLatin1(kVersion));
    QCoreApplication::setOrganizationName(QStringLiteral("StereoAvoid"));
}

int runGui(const RunOptions &options)
{
    MainWindow window(options.settings);
    if (auto loaded = loadDisparity(options))
        window.setDisparity(loaded->map, loaded->source);
    else
        window.showError(QString::fromStdString(loaded.error())); // the window stays open
    window.show();
    return QCoreApplication::exec();
}

} // namespace

int main(int argc, char **argv)
{
    QTextStream out(stdout);
    QTextStream err(stderr);

    QStringList arguments;
    for (int i = 0; i < argc; ++i)
        arguments << QString::fromLocal8Bit(argv[i]);

    CommandLine commandLine;
    const CommandLine::Outcome outcome = commandLine.parse(arguments);
    switch (outcome) {
    case CommandLine::Outcome::BadUsage:
        err << "stereo-avoid: " << commandLine.errorText() << Qt::endl;
        return ExitBadUsage;
    case CommandLine::Outcome::ShowVersion:
        out << kApplicationName << ' ' << kVersion << Qt::endl;
        return ExitDone;
    case CommandLine::Outcome::ShowHelp: {
        const QCoreApplication app(argc, argv);
        setApplicationInfo();
        out << commandLine.helpText();
        return ExitDone;
    }
    case CommandLine::Outcome::Run:
        break;
    }

    const RunOptions &options = commandLine.options();
    if (!options.logRules.isEmpty())
        QLoggingCategory::setFilterRules(QString(options.logRules).replace(QLatin1Char(';'), QLatin1Char('\n')));

    // Headless runs never touch a display, so they create no GUI application at all.
    if (options.mode == RunOptions::Mode::Headless) {
        const QCoreApplication app(argc, argv);
        setApplicationInfo();
        return runHeadless(options, out, err);
    }
    QApplication app(argc, argv);
    setApplicationInfo();
    return runGui(options);
}
