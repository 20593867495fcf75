#include "core/calibration/CalibrationReader.h"

#include "core/calibration/BoofCvCalibration.h"
#include "core/calibration/CalibrationFileDetail.h"
#include "core/calibration/OpenCvCalibrationFile.h"
#include "core/calibration/RosCameraInfo.h"
#include "core/calibration/triclops/TriclopsCalFile.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace stereoavoid::calibration_detail {

namespace {

namespace fsys = std::filesystem;

// The whole file, empty when it is missing or unreadable (openStorage then says why).
std::string wholeFile(const std::string &file)
{
    std::error_code ec;
    if (!fsys::is_regular_file(file, ec))
        return {};
    std::ifstream in(file, std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return in ? buffer.str() : std::string();
}

Expected<StereoCalibration> readFile(const std::string &file)
{
    // Triclops text is not YAML: it must not reach the YAML parser, which would misread it.
    if (std::string text = wholeFile(file); isTriclopsCalFile(file, text))
        return readTriclopsCalFile(file, std::move(text));
    auto storage = openStorage(file);
    if (!storage)
        return std::unexpected(storage.error());
    const cv::FileNode root = storage->root();
    if (isOpenCvCalibration(root))
        return readOpenCvCalibration(file, *storage);
    if (isBoofCvCalibration(root))
        return readBoofCvCalibration(file, root);
    if (isRosCameraInfo(root))
        return readRosCameraInfoPair(file);
    return fail(file, "no 'M1' matrix (3x3) and not a BoofCV or ROS calibration");
}

Expected<StereoCalibration> readFolder(const fsys::path &folder)
{
    std::error_code ec;
    const fsys::path left = folder / "left.yaml", right = folder / "right.yaml";
    if (fsys::exists(left, ec) || fsys::exists(right, ec)) {
        const std::string named = (fsys::exists(left, ec) ? left : right).string();
        return readRosCameraInfo(left.string(), right.string(), named);
    }
    for (const char *name : {"stereo.yaml", "intrinsics.yml", "extrinsics.yml", "calibration.yml"}) {
        if (fsys::is_regular_file(folder / name, ec))
            return readFile((folder / name).string());
    }
    return fail(folder.string(), "folder holds no left.yaml and right.yaml, stereo.yaml or intrinsics.yml");
}

} // namespace

} // namespace stereoavoid::calibration_detail

namespace stereoavoid {

std::expected<StereoCalibration, std::string> readCalibration(const std::string &path)
{
    using calibration_detail::fail;
    // Never let a bad file take the program down: OpenCV and the file system report by throwing.
    try {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            return calibration_detail::readFolder(path);
        return calibration_detail::readFile(path);
    } catch (const cv::Exception &e) {
        return fail(path, "cannot be read (" + e.err + ")");
    } catch (const std::exception &e) {
        return fail(path, std::string("cannot be read (") + e.what() + ")");
    }
}

} // namespace stereoavoid
