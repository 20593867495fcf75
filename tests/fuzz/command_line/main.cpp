// The stereo-avoid command line: the input is the arguments, one a line. "@PROFILE@" and "@CAL@"
// in an argument stand for a profile written from the text after the first NUL byte, as JSON and
// as a Triclops .cal, so that --profile reads it. The parse runs twice on one parser: a parse
// must keep nothing of the one before.

#include "app/CommandLine.h"
#include "tests/fuzz/ScratchFolder.h"

#include <cstddef>
#include <cstdint>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const fuzz::TwoFiles input = fuzz::splitAtNul(fuzz::bytesOf(data, size));
    // Names of devices and system files would make a run depend on the machine it runs on.
    for (const char *other : {"/dev", "/proc", "/sys"}) {
        if (input.first.contains(other))
            return 0;
    }
    const fuzz::ScratchFolder folder;
    if (!folder.isValid())
        return 0;
    const QString json = folder.write(QStringLiteral("profile.json"), input.second);
    const QString cal = folder.write(QStringLiteral("profile.cal"), input.second);

    QStringList arguments{QStringLiteral("stereo-avoid")};
    for (const QByteArray &line : input.first.split('\n')) {
        QString argument = QString::fromUtf8(line);
        argument.replace(QLatin1String("@PROFILE@"), json);
        argument.replace(QLatin1String("@CAL@"), cal);
        arguments.append(argument);
    }
    CommandLine commandLine;
    for (int run = 0; run < 2; ++run) {
        const CommandLine::Outcome outcome = commandLine.parse(arguments);
        if (outcome == CommandLine::Outcome::Run)
            (void)commandLine.options().teleop();
        (void)commandLine.errorText();
    }
    return 0;
}
