// BoofCV's stereo.yaml (two pinhole_radial_tangential cameras and rightToLeft in millimetres), as
// --calibration reads it, then rectified with.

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
    const QString file = folder.write(QStringLiteral("stereo.yaml"), fuzz::bytesOf(data, size));
    if (auto calibration = readCalibration(file.toStdString()))
        fuzz::useCalibration(*calibration);
    return 0;
}
