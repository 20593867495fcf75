// The threaded pipeline end to end (capture, match, statistics, decisions, delivery) beside a bare
// cv::StereoBM::compute on the same frames in the same run; latency; resident memory over 2,000
// frames. Prints figures and ratios; asserts nothing.
#include "BareStereoBM.h"
#include "core/io/ImagePairReader.h"
#include "core/pipeline/Pipeline.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <vector>

using namespace stereoavoid;

namespace {

using Clock = std::chrono::steady_clock;

// Rectified grey pairs from memory, as fast as they are asked for.
class MemorySource : public FrameSource
{
public:
    MemorySource(std::vector<ImagePair> pairs, long long count) : m_pairs(std::move(pairs)), m_count(count) {}
    std::string description() const override { return "memory"; }

protected:
    std::expected<void, std::string> openDevice() override { return {}; }
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds) override
    {
        if (m_served >= m_count)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "end"});
        const ImagePair &p = m_pairs[static_cast<std::size_t>(m_served++) % m_pairs.size()];
        CapturedPair pair;
        pair.left = p.left; // shared, not copied: the pipeline only reads them
        pair.right = p.right;
        pair.origin = "memory";
        return pair;
    }
    void closeDevice() override {}

private:
    std::vector<ImagePair> m_pairs;
    long long m_count;
    long long m_served = 0;
};

double residentMiB()
{
    std::ifstream statm("/proc/self/statm");
    long long pages = 0, resident = 0;
    statm >> pages >> resident;
    return double(resident) * 4096.0 / (1024.0 * 1024.0);
}

double percentile(std::vector<double> v, double p)
{
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
}

std::vector<ImagePair> framesAt(const std::vector<ImagePair> &raw, cv::Size size)
{
    std::vector<ImagePair> out;
    for (const ImagePair &p : raw) {
        ImagePair s;
        cv::Mat l, r;
        cv::cvtColor(p.left, l, cv::COLOR_BGR2GRAY);
        cv::cvtColor(p.right, r, cv::COLOR_BGR2GRAY);
        cv::resize(l, s.left, size);
        cv::resize(r, s.right, size);
        out.push_back(s);
    }
    return out;
}

void run(const std::vector<ImagePair> &frames, long long count, bool memoryReport)
{
    const cv::Size size = frames.front().left.size();

    // Bare OpenCV: the same matcher settings, the same frames, one after another.
    const MatcherParameters p;
    auto bm = makeBareStereoBM(p);
    cv::Mat out;
    const long long bareCount = std::min<long long>(count, 200);
    auto start = Clock::now();
    for (long long i = 0; i < bareCount; ++i) {
        const ImagePair &f = frames[static_cast<std::size_t>(i) % frames.size()];
        bm->compute(f.left, f.right, out);
    }
    const double bareFps = double(bareCount) / std::chrono::duration<double>(Clock::now() - start).count();

    Pipeline pipeline;
    pipeline.setDelivery(Pipeline::Delivery::EveryFrame);
    (void)pipeline.setSettings(Settings{});
    pipeline.setSource(std::make_unique<MemorySource>(frames, count));
    std::vector<double> latencies;
    latencies.reserve(static_cast<std::size_t>(count));
    long long results = 0;
    bool ended = false;
    std::vector<std::pair<long long, double>> memory;
    QEventLoop loop;
    QObject::connect(&pipeline, &Pipeline::resultReady, &loop, [&](const PipelineResult &r) {
        latencies.push_back(r.measurements.latencyMs);
        ++results;
        if (memoryReport && (results == 100 || results % 500 == 0))
            memory.emplace_back(results, residentMiB());
    });
    QObject::connect(&pipeline, &Pipeline::sourceEnded, &loop, [&] { ended = true; });
    QTimer idle;
    QObject::connect(&idle, &QTimer::timeout, &loop, [&] {
        if (ended && pipeline.isIdle())
            loop.quit();
    });
    idle.start(5);
    start = Clock::now();
    pipeline.start();
    loop.exec();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    pipeline.stop();
    const double pipelineFps = double(results) / seconds;

    std::printf("%4dx%-4d %7lld frames  pipeline %6.1f fps  bare StereoBM %6.1f fps  ratio %.2f  latency median %.1f ms, "
                "p99 %.1f ms\n",
                size.width, size.height, results, pipelineFps, bareFps, pipelineFps / bareFps,
                percentile(latencies, 0.5), percentile(latencies, 0.99));
    if (memoryReport) {
        std::printf("resident memory:");
        for (const auto &[n, mib] : memory)
            std::printf("  %lld: %.1f MiB", n, mib);
        std::printf("\n");
    }
}

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    const std::string folder = STEREOAVOID_SOURCE_DIR "/resources/samples/bumblebee2/";
    std::vector<ImagePair> raw;
    for (const char *name : {"chair01", "garden01", "lantern01", "stones01", "wall01"}) {
        auto pair = readImagePair(folder + name + "_left.jpg", folder + name + "_right.jpg");
        if (pair)
            raw.push_back(std::move(*pair));
    }
    std::printf("threaded pipeline vs bare cv::StereoBM::compute, 256 disparities, block 15, Bumblebee2 scenes\n");
    run(framesAt(raw, {640, 480}), 2000, true);
    run(framesAt(raw, {1024, 768}), 200, false);
    return 0;
}
