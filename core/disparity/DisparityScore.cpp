#include "core/disparity/DisparityScore.h"

#include <algorithm>
#include <cmath>

namespace stereoavoid {

DisparityScore scoreDisparity(const DisparityMap &estimate, const DisparityMap &truth, double tolerance, int border,
                              int firstColumn)
{
    DisparityScore score;
    if (estimate.pixels.size() != truth.pixels.size())
        return score;
    double squared = 0.0;
    long long estimated = 0;
    const int x0 = std::max(border, firstColumn);
    for (int y = border; y < truth.height() - border; ++y) {
        const float *t = truth.pixels.ptr<float>(y);
        const float *e = estimate.pixels.ptr<float>(y);
        for (int x = x0; x < truth.width() - border; ++x) {
            if (std::isnan(t[x]))
                continue;
            ++score.scored;
            if (std::isnan(e[x])) {
                ++score.missing;
                ++score.bad;
                continue;
            }
            const double error = double(e[x]) - double(t[x]);
            squared += error * error;
            ++estimated;
            if (std::abs(error) > tolerance)
                ++score.bad;
        }
    }
    score.rmsError = estimated > 0 ? std::sqrt(squared / double(estimated)) : 0.0;
    return score;
}

} // namespace stereoavoid
