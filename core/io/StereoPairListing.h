#pragma once

#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

struct StereoPairFiles {
    std::string left;
    std::string right;
    std::string name; // what the pair is called in reports: the common stem ("chair01")
};

// The stereo pairs of a folder, in natural order ("left2" before "left10"). Layouts:
// NAME_left.EXT + NAME_right.EXT; leftNN.EXT + rightNN.EXT (OpenCV's samples); left/ + right/
// folders; KITTI image_0/ + image_1/ or image_2/ + image_3/. A left image without its right
// partner (or the reverse) is an error that names the file.
std::expected<std::vector<StereoPairFiles>, std::string> listStereoPairs(const std::string &folder);

// Natural ordering of names: runs of digits compare as numbers.
bool naturalLess(const std::string &a, const std::string &b);

} // namespace stereoavoid
