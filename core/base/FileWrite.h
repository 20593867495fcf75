#pragma once

#include <expected>
#include <span>
#include <string>

namespace stereoavoid {

// Writes a whole file through a temporary one renamed into place (QSaveFile): a reader never sees
// half a file, and a failed write leaves the old one. The error names the file and the reason.
std::expected<void, std::string> writeWholeFile(const std::string &path, std::span<const char> bytes);

inline std::expected<void, std::string> writeWholeFile(const std::string &path, const std::string &text)
{
    return writeWholeFile(path, std::span<const char>(text.data(), text.size()));
}

} // namespace stereoavoid
