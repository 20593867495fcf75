#include "core/capture/dc1394/Dc1394CameraList.h"

#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/Dc1394Log.h"
#include "core/capture/dc1394/LibDc1394Bus.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <iterator>
#include <string_view>

namespace stereoavoid {

namespace {

bool containsIgnoringCase(std::string_view text, std::string_view word)
{
    return std::search(text.begin(), text.end(), word.begin(), word.end(), [](char a, char b) {
               return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
           }) != text.end();
}

bool isBumblebee2(const Dc1394CameraId &id)
{
    return containsIgnoringCase(id.model, "Bumblebee2") || containsIgnoringCase(id.model, "BB2");
}

std::string describeCameras(const std::vector<Dc1394CameraId> &cameras)
{
    std::string text;
    for (const Dc1394CameraId &id : cameras) {
        if (!text.empty())
            text += ", ";
        text += describeDc1394Camera(id);
    }
    return text;
}

} // namespace

// The GUID text lives with the list, which is where users read it.
std::optional<std::uint64_t> Bumblebee2Camera::parseGuid(std::string_view text)
{
    if (text.starts_with("0x") || text.starts_with("0X"))
        text.remove_prefix(2);
    if (text.empty() || text.size() > 16)
        return std::nullopt;
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
    if (error != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

std::string Bumblebee2Camera::formatGuid(std::uint64_t guid)
{
    char text[20];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(guid));
    return text;
}

std::string noDc1394CameraMessage()
{
    return "dc1394: no camera found on the IEEE-1394 bus (is the Bumblebee2 plugged in and powered, and /dev/fw* readable?)";
}

std::string describeDc1394Camera(const Dc1394CameraId &id)
{
    std::string text = Bumblebee2Camera::formatGuid(id.guid) + " (";
    text += id.vendor.empty() ? std::string() : id.vendor + " ";
    text += id.model.empty() ? std::string("unknown model") : id.model;
    return text + ")";
}

std::expected<std::vector<CameraListing>, std::string> listDc1394Cameras(Dc1394Bus &bus)
{
    auto cameras = bus.enumerateCameras();
    if (!cameras)
        return std::unexpected(cameras.error());
    std::vector<CameraListing> listings;
    listings.reserve(cameras->size());
    for (const Dc1394CameraId &id : *cameras) {
        CameraListing listing;
        listing.guid = Bumblebee2Camera::formatGuid(id.guid);
        listing.spec = "dc1394:" + listing.guid;
        listing.model = id.model;
        listing.vendor = id.vendor;
        listings.push_back(std::move(listing));
    }
    return listings;
}

std::expected<std::vector<CameraListing>, std::string> listDc1394Cameras()
{
    LibDc1394Bus bus;
    return listDc1394Cameras(bus);
}

std::expected<Dc1394CameraId, std::string> chooseBumblebee2(const std::vector<Dc1394CameraId> &cameras,
                                                             std::optional<std::uint64_t> guid)
{
    if (cameras.empty())
        return std::unexpected(noDc1394CameraMessage());
    if (guid) {
        const auto found = std::find_if(cameras.begin(), cameras.end(), [&](const auto &id) { return id.guid == *guid; });
        if (found == cameras.end()) {
            return std::unexpected("dc1394: no camera with GUID " + Bumblebee2Camera::formatGuid(*guid)
                                   + " on the IEEE-1394 bus; found: " + describeCameras(cameras));
        }
        if (!isBumblebee2(*found))
            qCWarning(lcDc1394).noquote() << "camera" << QString::fromStdString(describeDc1394Camera(*found))
                                          << "does not call itself a Bumblebee2; using it as one";
        return *found;
    }
    std::vector<Dc1394CameraId> bumblebees;
    std::copy_if(cameras.begin(), cameras.end(), std::back_inserter(bumblebees), isBumblebee2);
    if (bumblebees.size() == 1)
        return bumblebees.front();
    if (bumblebees.empty()) {
        return std::unexpected("dc1394: no Bumblebee2 among the IEEE-1394 cameras found: " + describeCameras(cameras)
                               + "; choose one with dc1394:GUID");
    }
    return std::unexpected("dc1394: " + std::to_string(bumblebees.size())
                           + " Bumblebee2 cameras on the IEEE-1394 bus and no GUID given: " + describeCameras(bumblebees)
                           + "; choose one with dc1394:GUID");
}

} // namespace stereoavoid
