// A Triclops calibration's stored stereo settings as a profile (--profile FILE.cal): the text
// parsed in memory, as read from a camera, turned into matcher settings and checked the way the
// command line checks a profile.

#include "core/calibration/triclops/TriclopsFile.h"
#include "core/settings/SettingsCheck.h"
#include "core/settings/TriclopsProfile.h"

#include <cstddef>
#include <cstdint>
#include <string>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    const auto calibration = parseTriclopsCalibration(text, "camera.cal");
    if (!calibration)
        return 0;
    (void)calibration->rightCamera();
    (void)calibration->leftCamera();
    for (const int width : {0, 640, 1024}) {
        const Settings settings = triclopsProfile(*calibration, Settings{}, width);
        if (settings.matcher.validate())
            (void)checkReachable(settings, 0);
        (void)settings.decisionParameters();
    }
    return 0;
}
