#include "core/BundledSample.h"

#include <QFile>

#include <cstdint>
#include <span>

namespace stereoavoid {

std::expected<DisparityMap, std::string> BundledSample::disparityMap()
{
    QFile file(QStringLiteral(":/samples/middlebury-teddy/disp2.png"));
    if (!file.open(QIODevice::ReadOnly))
        return std::unexpected(std::string(kName) + ": missing from this build");
    const QByteArray bytes = file.readAll();
    return decodeDisparityMap(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        kName, encoding());
}

} // namespace stereoavoid
