// A ROS camera_info pair (left.yaml, right.yaml; the input holds them with a NUL byte between), as
// --calibration reads a folder holding them, then rectified with.

#include "core/calibration/CalibrationReader.h"
#include "tests/fuzz/CalibrationUse.h"
#include "tests/fuzz/ScratchFolder.h"

#include <cstddef>
#include <cstdint>

using namespace stereoavoid;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const fuzz::ScratchFolder folder;
    if (!folder.isValid())
        return 0;
    const fuzz::TwoFiles files = fuzz::splitAtNul(fuzz::bytesOf(data, size));
    folder.write(QStringLiteral("camera/left.yaml"), files.first);
    if (files.hasSecond)
        folder.write(QStringLiteral("camera/right.yaml"), files.second);
    if (auto calibration = readCalibration(folder.path(QStringLiteral("camera")).toStdString()))
        fuzz::useCalibration(*calibration);
    return 0;
}
