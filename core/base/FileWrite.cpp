#include "core/base/FileWrite.h"

#include <QSaveFile>

namespace stereoavoid {

std::expected<void, WriteFailure> writeWholeFile(const QString &path, QByteArrayView bytes)
{
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes.data(), bytes.size()) != bytes.size() || !file.commit())
        return std::unexpected(WriteFailure{file.errorString().toStdString()});
    return {};
}

std::expected<void, std::string> writeWholeFile(const std::string &path, std::span<const char> bytes)
{
    const QByteArrayView view(bytes.data(), static_cast<qsizetype>(bytes.size()));
    const auto written = writeWholeFile(QString::fromStdString(path), view);
    if (!written)
        return std::unexpected(path + ": cannot be written (" + written.error().reason + ")");
    return {};
}

} // namespace stereoavoid
