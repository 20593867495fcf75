// Point Grey's Triclops factory calibration (a Bumblebee2's .cal text) as --calibration FILE.cal
// reads it: the geometry and the B-spline warps, then rectified with the warps' maps.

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
    const QString file = folder.write(QStringLiteral("factory.cal"), fuzz::bytesOf(data, size));
    if (auto calibration = readCalibration(file.toStdString()))
        fuzz::useCalibration(*calibration);
    return 0;
}
