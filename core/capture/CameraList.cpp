#include "core/capture/CameraList.h"

#include "core/capture/dc1394/Dc1394CameraList.h"

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace stereoavoid {

namespace {

// The first line of a small sysfs file, trimmed; empty when there is none.
std::string firstLine(const std::filesystem::path &path)
{
    std::ifstream file(path);
    std::string line;
    std::getline(file, line);
    const auto end = line.find_last_not_of(" \t\r\n");
    const auto begin = line.find_first_not_of(" \t");
    if (end == std::string::npos || begin == std::string::npos)
        return {};
    return line.substr(begin, end - begin + 1);
}

std::optional<int> deviceIndex(const std::string &name)
{
    constexpr std::string_view prefix = "video";
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0)
        return std::nullopt;
    int index = -1;
    const char *begin = name.data() + prefix.size();
    const char *end = name.data() + name.size();
    const auto [last, ec] = std::from_chars(begin, end, index);
    if (ec != std::errc() || last != end || index < 0)
        return std::nullopt;
    return index;
}

} // namespace

std::string formatCameraListing(const CameraListing &camera)
{
    const std::string model = camera.model.empty() ? "unknown model" : camera.model;
    const std::string vendor = camera.vendor.empty() ? "unknown vendor" : camera.vendor;
    return camera.spec + "  " + model + " (" + vendor + ")";
}

std::optional<V4l2FrameSize> openV4l2WithOpenCv(int index)
{
    try {
        cv::VideoCapture capture;
        if (!capture.open(index, cv::CAP_V4L2))
            return std::nullopt;
        return V4l2FrameSize{static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)),
                             static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT))};
    } catch (const cv::Exception &) {
        return std::nullopt;
    }
}

std::vector<CameraListing> listV4l2Cameras(const std::string &classFolder, const V4l2Opener &open)
{
    std::vector<std::pair<int, std::filesystem::path>> devices;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(classFolder, ec), end; !ec && it != end; it.increment(ec)) {
        if (const auto index = deviceIndex(it->path().filename().string()))
            devices.emplace_back(*index, it->path());
    }
    std::sort(devices.begin(), devices.end());

    std::vector<CameraListing> cameras;
    for (const auto &[index, folder] : devices) {
        const auto size = open(index);
        if (!size || size->width < 2 || size->width % 2 != 0 || size->width < 2 * size->height)
            continue;
        CameraListing camera;
        camera.spec = "v4l2:" + std::to_string(index);
        camera.model = firstLine(folder / "name");
        // device is the USB interface; its parent, the USB device, names the manufacturer.
        camera.vendor = firstLine(folder / "device" / ".." / "manufacturer");
        cameras.push_back(std::move(camera));
    }
    return cameras;
}

CameraSearch listCameras()
{
    CameraSearch search;
    if (auto dc1394 = listDc1394Cameras())
        search.cameras = std::move(*dc1394);
    else
        search.problems.push_back("dc1394: " + dc1394.error());
    std::vector<CameraListing> v4l2 = listV4l2Cameras();
    search.cameras.insert(search.cameras.end(), std::make_move_iterator(v4l2.begin()), std::make_move_iterator(v4l2.end()));
    return search;
}

} // namespace stereoavoid
