#include "core/base/FileWrite.h"

#include <QSaveFile>

namespace stereoavoid {

std::expected<void, std::string> writeWholeFile(const std::string &path, std::span<const char> bytes)
{
    QSaveFile file(QString::fromStdString(path));
    const auto size = static_cast<qint64>(bytes.size());
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes.data(), size) != size || !file.commit())
        return std::unexpected(path + ": cannot be written (" + file.errorString().toStdString() + ")");
    return {};
}

} // namespace stereoavoid
