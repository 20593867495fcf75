// The decision step (window statistics and all three methods) per map, beside one plain read of
// the same map (cv::sum over it). Prints figures and ratios; asserts nothing.
#include "core/decision/Decision.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <vector>

using namespace stereoavoid;

namespace {

using Clock = std::chrono::steady_clock;

template <typename F>
double medianMicroseconds(F &&work, int repeats)
{
    std::vector<double> samples;
    samples.reserve(static_cast<std::size_t>(repeats));
    for (int i = 0; i < repeats; ++i) {
        const auto start = Clock::now();
        work();
        samples.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    }
    std::nth_element(samples.begin(), samples.begin() + repeats / 2, samples.end());
    return samples[static_cast<std::size_t>(repeats / 2)];
}

DisparityMap randomMap(int width, int height)
{
    DisparityMap map;
    map.pixels.create(height, width);
    cv::RNG rng(12345);
    rng.fill(map.pixels, cv::RNG::UNIFORM, 0.0, 256.0);
    cv::Mat1f noise(height, width);
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
    map.pixels.setTo(std::numeric_limits<float>::quiet_NaN(), noise < 0.15); // 15 % unmatched
    map.blindColumns = 256;
    return map;
}

} // namespace

int main()
{
    std::printf("decision step vs one plain read (cv::sum) of the same float map; median of 2000 runs\n");
    std::printf("%-10s %12s %12s %8s %10s\n", "size", "decide us", "read us", "ratio", "decide GB/s");
    volatile double sink = 0;
    for (const auto &[w, h] : {std::pair{640, 480}, std::pair{1024, 768}}) {
        const DisparityMap map = randomMap(w, h);
        DecisionParameters parameters;
        const double decide = medianMicroseconds([&] { sink = sink + evaluate(map, parameters).summaries[1].mean; }, 2000);
        const double read = medianMicroseconds([&] { sink = sink + cv::sum(map.pixels)[0]; }, 2000);
        const double gbps = double(map.pixels.total() * sizeof(float)) / (decide * 1e-6) / 1e9;
        std::printf("%4dx%-5d %12.1f %12.1f %8.2f %10.2f\n", w, h, decide, read, decide / read, gbps);
    }
    return 0;
}
