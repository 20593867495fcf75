#pragma once

// Parsers that only take a path get the input as a file in a folder of its own, made for one
// input and removed after it, so that nothing one input wrote is seen by the next.

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QString>
#include <QTemporaryDir>

#include <cstdint>
#include <string>

namespace stereoavoid::fuzz {

class ScratchFolder
{
public:
    ScratchFolder()
        : m_dir(QFileInfo(QStringLiteral("/dev/shm")).isWritable() ? QStringLiteral("/dev/shm/stereoavoid-fuzz-XXXXXX")
                                                                    : QDir::tempPath() + QStringLiteral("/stereoavoid-fuzz-XXXXXX"))
    {
    }

    bool isValid() const { return m_dir.isValid(); }
    QString path(const QString &name) const { return m_dir.filePath(name); }

    // Writes `bytes` into the file `name` (a relative path; its folders are made) and returns its path.
    QString write(const QString &name, const QByteArray &bytes) const
    {
        const QString file = path(name);
        QDir().mkpath(QFileInfo(file).absolutePath());
        QFile out(file);
        if (out.open(QIODevice::WriteOnly))
            out.write(bytes);
        return file;
    }

private:
    QTemporaryDir m_dir;
};

inline QByteArray bytesOf(const std::uint8_t *data, std::size_t size)
{
    return QByteArray(reinterpret_cast<const char *>(data), static_cast<qsizetype>(size));
}

// Inputs made of two files hold them one after the other with a NUL byte between (text formats
// have none of their own); without one, the second file is absent.
struct TwoFiles {
    QByteArray first;
    QByteArray second;
    bool hasSecond = false;
};

inline TwoFiles splitAtNul(const QByteArray &bytes)
{
    const qsizetype at = bytes.indexOf('\0');
    if (at < 0)
        return {bytes, {}, false};
    return {bytes.left(at), bytes.mid(at + 1), true};
}

} // namespace stereoavoid::fuzz
