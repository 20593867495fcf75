#include "core/io/BundledSample.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <memory>
#include <mutex>

namespace stereoavoid {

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
