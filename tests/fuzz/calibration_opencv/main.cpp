// An OpenCV FileStorage stereo calibration (YAML, XML or JSON: M1 D1 M2 D2 R T ...), as
// --calibration reads it, then rectified with. With a NUL byte in the input, the two halves are
// stereo_calib's intrinsics.yml and extrinsics.yml, and the first is named.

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
    QString named;
    if (files.hasSecond) {
        named = folder.write(QStringLiteral("intrinsics.yml"), files.first);
        folder.write(QStringLiteral("extrinsics.yml"), files.second);
    } else {
        named = folder.write(QStringLiteral("calibration.yml"), files.first);
    }
    if (auto calibration = readCalibration(named.toStdString()))
        fuzz::useCalibration(*calibration);
    return 0;
}
