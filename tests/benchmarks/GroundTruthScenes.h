#pragma once

// The pairs with ground truth that the accuracy benchmarks score: the Middlebury pairs in the
// repository, and KITTI #70 from the shared data when it is there (it may not be copied in).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace stereoavoid {

struct GroundTruthScene {
    const char *name;
    std::string left, right, truth;
    double divisor;     // the truth file's value per pixel of disparity
    int numDisparities; // a search range that covers the scene
};

inline std::vector<GroundTruthScene> groundTruthScenes(const std::string &root, const std::string &shared)
{
    const std::string t = root + "/tests/data/";
    std::vector<GroundTruthScene> scenes{
        {"tsukuba", t + "middlebury-tsukuba/im3.png", t + "middlebury-tsukuba/im4.png",
         t + "middlebury-tsukuba/truedisp.row3.col3.pgm", 16, 16},
        {"venus", t + "middlebury-venus/im2.png", t + "middlebury-venus/im6.png", t + "middlebury-venus/disp2.pgm", 8, 32},
        {"teddy", t + "middlebury-teddy/im2.png", t + "middlebury-teddy/im6.png", t + "middlebury-teddy/disp2.png", 4, 64},
    };
    const std::string kitti = shared + "/kitti/stereo2012_training_000070/";
    if (std::filesystem::exists(kitti))
        scenes.push_back({"kitti-70", kitti + "image_0/000070_10.png", kitti + "image_1/000070_10.png",
                          kitti + "disp_noc/000070_10.png", 256, 192});
    else
        std::printf("(KITTI not found at %s: skipped)\n", kitti.c_str());
    return scenes;
}

} // namespace stereoavoid
