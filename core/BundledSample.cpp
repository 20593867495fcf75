#include "core/BundledSample.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>

namespace stereoavoid {

std::expected<DisparityMap, std::string> BundledSample::disparityMap()
{
    QFile file(QStringLiteral(":/samples/middlebury-teddy/disp2.png"));
    if (!file.open(QIODevice::ReadOnly))
        return std::unexpected(std::string(kDisparityName) + ": missing from this build");
    const QByteArray bytes = file.readAll();
    return decodeDisparityMap(
        std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
        kDisparityName, disparityEncoding());
}

std::expected<std::string, std::string> BundledSample::bumblebeeFolder()
{
    static std::mutex mutex;
    static std::unique_ptr<QTemporaryDir> folder;
    const std::lock_guard lock(mutex);
    if (folder)
        return folder->path().toStdString();

    auto unpacked = std::make_unique<QTemporaryDir>(QDir::tempPath() + QStringLiteral("/stereo-avoid-sample-XXXXXX"));
    if (!unpacked->isValid())
        return std::unexpected("sample: cannot unpack into " + QDir::tempPath().toStdString() + ": "
                               + unpacked->errorString().toStdString());
    const QDir resources(QStringLiteral(":/samples/bumblebee2"));
    for (const QString &name : resources.entryList(QDir::Files)) {
        const QString target = unpacked->filePath(name);
        if (!QFile::copy(resources.filePath(name), target))
            return std::unexpected("sample: cannot unpack " + name.toStdString() + " into " + unpacked->path().toStdString());
        QFile::setPermissions(target, QFile::ReadOwner | QFile::WriteOwner | QFile::ReadGroup | QFile::ReadOther);
    }
    folder = std::move(unpacked);
    return folder->path().toStdString();
}

} // namespace stereoavoid
