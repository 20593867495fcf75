#pragma once

#include <QString>

#include <string_view>

namespace stereoavoid {

// Our texts are UTF-8 std::strings; Qt wants QStrings.
inline QString qs(std::string_view text)
{
    return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

} // namespace stereoavoid
