#include "core/capture/dc1394/Bumblebee2FactoryCalibration.h"

#include "core/base/FileWrite.h"
#include "core/capture/dc1394/Dc1394Log.h"

#include <QDir>
#include <QStandardPaths>

#include <filesystem>
#include <optional>
#include <system_error>

namespace stereoavoid {

namespace {

// Point Grey keeps the Triclops calibration in the camera: its length at 0x1FFC, the text from
// 0x2000, each register holding 4 bytes most significant first.
constexpr std::uint64_t kConfigLengthRegister = 0x1FFC;
constexpr std::uint64_t kConfigDataRegister = 0x2000;
constexpr std::uint32_t kMaxCalibrationBytes = 1u << 20;

std::optional<std::string> readCalibrationText(Dc1394Bus &bus)
{
    auto length = bus.readControlRegister(kConfigLengthRegister);
    if (!length) {
        qCWarning(lcDc1394).noquote() << "no factory calibration:" << QString::fromStdString(length.error());
        return std::nullopt;
    }
    if (*length == 0 || *length > kMaxCalibrationBytes) {
        qCWarning(lcDc1394) << "no factory calibration: stored length" << *length;
        return std::nullopt;
    }
    std::string text;
    text.reserve(*length + 3);
    for (std::uint32_t offset = 0; offset < *length; offset += 4) {
        auto word = bus.readControlRegister(kConfigDataRegister + offset);
        if (!word) {
            qCWarning(lcDc1394).noquote() << "factory calibration unreadable:" << QString::fromStdString(word.error());
            return std::nullopt;
        }
        for (int shift = 24; shift >= 0; shift -= 8)
            text.push_back(static_cast<char>((*word >> shift) & 0xFFu));
    }
    text.resize(*length);
    if (const auto end = text.find('\0'); end != std::string::npos)
        text.resize(end);
    return text;
}

// Saved even when nobody asked, so that calibrationFile() always offers the camera's own
// calibration to rectify its frames.
std::string defaultCalibrationFolder()
{
    const QString cache = QStandardPaths::writableLocation(QStandardPaths::CacheLocation);
    if (!cache.isEmpty())
        return (cache + QStringLiteral("/calibration")).toStdString();
    return (QDir::tempPath() + QStringLiteral("/stereo-avoid-calibration")).toStdString();
}

} // namespace

Bumblebee2FactoryCalibration loadFactoryCalibration(Dc1394Bus &bus, const std::string &guidText,
                                                    const std::string &folder)
{
    std::optional<std::string> text = readCalibrationText(bus);
    if (!text)
        return {};
    Bumblebee2FactoryCalibration calibration{std::move(*text), {}};

    const std::filesystem::path directory(folder.empty() ? defaultCalibrationFolder() : folder);
    std::error_code error; // a folder that cannot be made shows as a failed write below
    std::filesystem::create_directories(directory, error);
    const std::string path = (directory / ("bumblebee2-" + guidText + ".cal")).string();
    if (!writeWholeFile(path, calibration.text)) {
        qCWarning(lcDc1394).noquote() << "could not save the factory calibration to" << QString::fromStdString(path);
        return calibration;
    }
    calibration.file = path;
    qCInfo(lcDc1394).noquote() << "factory calibration saved to" << QString::fromStdString(calibration.file);
    return calibration;
}

} // namespace stereoavoid
