#include "core/calibration/triclops/TriclopsCalFile.h"

#include "core/calibration/triclops/TriclopsFile.h"
#include "core/calibration/triclops/TriclopsWarp.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <utility>

namespace stereoavoid::calibration_detail {

namespace {

// Triclops text is a keyword and its values a line, never YAML's "key:": the camera writes
// Version first; a file without it is still recognised by its focal length and warp blocks.
bool isTriclops(const std::string &text)
{
    std::istringstream in(text);
    bool first = true, focalLength = false, warp = false;
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        std::string keyword;
        if (!(words >> keyword) || keyword[0] == '#')
            continue;
        keyword.erase(std::remove(keyword.begin(), keyword.end(), '\0'), keyword.end());
        if (first && keyword == "Version")
            return true;
        first = false;
        focalLength = focalLength || keyword == "FocalLength";
        warp = warp || keyword == "BeginWarp";
        if (focalLength && warp)
            return true;
    }
    return false;
}

bool hasCalExtension(const std::string &file)
{
    std::string extension = std::filesystem::path(file).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return extension == ".cal";
}

} // namespace

bool isTriclopsCalFile(const std::string &file, const std::string &text)
{
    return text.find_first_not_of(" \t\r\n") != std::string::npos && (isTriclops(text) || hasCalExtension(file));
}

Expected<StereoCalibration> readTriclopsCalFile(const std::string &file, std::string text)
{
    auto parsed = parseTriclopsCalibration(text, file);
    if (!parsed)
        return std::unexpected(parsed.error());
    return triclopsRawCalibration(*parsed, std::move(text));
}

} // namespace stereoavoid::calibration_detail
