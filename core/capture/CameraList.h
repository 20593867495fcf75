#pragma once

#include "core/capture/CameraControls.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// The cameras this machine has, for --list-cameras and the window's camera picker: Bumblebee2s
// on IEEE-1394 (dc1394:GUID), then V4L2 devices that OpenCV opens as side-by-side stereo
// (v4l2:N). Nothing found is an empty list, not an error; a bus that could not be searched
// (libdc1394 without an IEEE-1394 controller) is a problem to mention beside the list.
struct CameraSearch {
    std::vector<CameraListing> cameras;
    std::vector<std::string> problems; // "dc1394: libdc1394 could not start (...)"
};
CameraSearch listCameras();

// One line of --list-cameras: "SPEC  MODEL (VENDOR)".
std::string formatCameraListing(const CameraListing &camera);

// The dc1394 part is listDc1394Cameras() of core/capture/dc1394/Dc1394CameraList.h.

// A frame size, as OpenCV opens /dev/videoN; none when it cannot.
struct V4l2FrameSize {
    int width = 0;
    int height = 0;
};
using V4l2Opener = std::function<std::optional<V4l2FrameSize>(int index)>;
// Opens the device with cv::CAP_V4L2 and reads its frame size.
std::optional<V4l2FrameSize> openV4l2WithOpenCv(int index);

// The V4L2 part, from the devices under `classFolder` (/sys/class/video4linux: videoN/name is
// the model, the USB device's manufacturer the vendor). A device is listed when `open` gives a
// frame of even width at least twice its height: two images side by side. Sorted by N.
std::vector<CameraListing> listV4l2Cameras(const std::string &classFolder = "/sys/class/video4linux",
                                           const V4l2Opener &open = openV4l2WithOpenCv);

} // namespace stereoavoid
