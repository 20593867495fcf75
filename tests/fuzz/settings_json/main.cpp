// Settings as versioned JSON (profiles and recordings hold them) and a profile's "camera" object,
// parsed in memory; what reads must write out and read back the same.

#include "core/settings/SettingsCheck.h"
#include "core/settings/SettingsJson.h"
#include "tests/fuzz/ScratchFolder.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace stereoavoid;

namespace {

[[noreturn]] void fail(const char *what, const QJsonObject &written, const std::string &why)
{
    std::fprintf(stderr, "%s\nwritten: %s\n%s\n", what, QJsonDocument(written).toJson(QJsonDocument::Compact).constData(),
                 why.c_str());
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const QJsonDocument document = QJsonDocument::fromJson(fuzz::bytesOf(data, size));
    if (!document.isObject())
        return 0;
    const QJsonObject json = document.object();

    if (const auto settings = settingsFromJson(json)) {
        if (settings->matcher.validate())
            (void)checkReachable(*settings, 0);
        (void)settings->decisionParameters();
        const QJsonObject written = settingsToJson(*settings);
        const auto again = settingsFromJson(written);
        if (!again)
            fail("settings written as JSON do not read back", written, again.error());
        if (const QJsonObject reread = settingsToJson(*again); reread != written)
            fail("settings written as JSON read back as others", written,
                 "read back: " + QJsonDocument(reread).toJson(QJsonDocument::Compact).toStdString());
    }
    if (const auto camera = cameraSettingsFromJson(json.value(QStringLiteral("camera")))) {
        const QJsonObject written = cameraSettingsToJson(*camera);
        const auto again = cameraSettingsFromJson(written);
        if (!again)
            fail("camera settings written as JSON do not read back", written, again.error());
        if (const QJsonObject reread = cameraSettingsToJson(*again); reread != written)
            fail("camera settings written as JSON read back as others", written,
                 "read back: " + QJsonDocument(reread).toJson(QJsonDocument::Compact).toStdString());
    }
    return 0;
}
