#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace stereoavoid {

// cv::filterSpeckles for 16-bit disparity maps, with the same result, on every thread: a speckle
// is a 4-connected region of pixels other than newValue whose neighbours differ by at most
// maxDiff; a region of at most maxSize pixels becomes newValue. Regions are found as runs along
// the rows, joined row to row within bands labelled in parallel, then across the bands; OpenCV's
// flood fill visits every pixel on one thread and was a sixth of the SAD matcher's time.
// Buffers are kept between calls.
class SpeckleFilter
{
public:
    void apply(cv::Mat &map, short newValue, int maxSize, int maxDiff);

private:
    struct Run {
        int row = 0, begin = 0, end = 0; // columns [begin, end)
    };
    struct Band {
        int rowBegin = 0, rowEnd = 0;
        std::vector<Run> runs;
        std::vector<int> rowFirst; // per row of the band, its first run; one more at the end
        int offset = 0;            // index of the band's first run among all runs
        std::vector<int> parent;   // the band's joins, by index in runs
    };

    std::vector<Band> m_bands;
    std::vector<int> m_parent;
    std::vector<int> m_size;
};

} // namespace stereoavoid
