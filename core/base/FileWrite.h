#pragma once

#include <QByteArrayView>
#include <QString>

#include <expected>
#include <span>
#include <string>

namespace stereoavoid {

// Why a whole-file write failed, in the system's words ("No space left on device"), for callers
// that word their own message around it.
struct WriteFailure {
    std::string reason;
};

// Writes a whole file through a temporary one renamed into place (QSaveFile): a reader never sees
// half a file, and a failed write leaves the old one.
std::expected<void, WriteFailure> writeWholeFile(const QString &path, QByteArrayView bytes);

// The same, with the message made: "PATH: cannot be written (REASON)".
std::expected<void, std::string> writeWholeFile(const std::string &path, std::span<const char> bytes);

inline std::expected<void, std::string> writeWholeFile(const std::string &path, const std::string &text)
{
    return writeWholeFile(path, std::span<const char>(text.data(), text.size()));
}

} // namespace stereoavoid
