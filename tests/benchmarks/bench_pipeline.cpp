// The threaded pipeline end to end (capture, match, statistics, decisions, delivery) at 640x480 and
// 1024x768. Throughput beside a bare cv::StereoBM::compute on the same frames in the same run, as
// per-run ratios over 5 runs. Each frame's latency (capture time to resultReady) against its bound,
// its own stage times plus one frame interval, from a free-running source (every frame, as fast as
// processed) and from one paced like the paper's camera (640x480 at 48 fps, 1024x768 at 20 fps,
// the newest frame winning). Resident memory over 2,000 frames. Prints figures; asserts nothing.
#include "BareStereoBM.h"
#include "BenchmarkTiming.h"
#include "core/capture/PacedClock.h"
#include "core/io/ImagePairReader.h"
#include "core/pipeline/Pipeline.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <vector>

using namespace stereoavoid;

namespace {

constexpr int kRuns = 5;

// Grey pairs from memory: as fast as they are asked for, or paced like a camera that keeps its
// newest frame: each frame is stamped with the time it was due, and a grab that comes late gets
// the newest frame due, the ones it passed over counted as skipped.
class MemorySource : public FrameSource
{
public:
    MemorySource(std::vector<ImagePair> pairs, long long count, std::chrono::microseconds period)
        : m_pairs(std::move(pairs)), m_count(count)
    {
        m_clock.setPeriod(period);
    }
    std::string description() const override { return "memory"; }
    long long framesSkipped() const override { return m_skipped; }

protected:
    std::expected<void, std::string> openDevice() override
    {
        m_clock.restart();
        return {};
    }
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds) override
    {
        if (m_served >= m_count)
            return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "end"});
        CapturedPair pair;
        if (m_clock.period().count() > 0) {
            if (!m_clock.waitForNextFrame())
                return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "closed"});
            // Each further call with the next frame due returns at once, one period later.
            while (std::chrono::steady_clock::now() - m_clock.frameTime() >= m_clock.period()) {
                if (!m_clock.waitForNextFrame())
                    return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "closed"});
                ++m_skipped;
                ++m_served;
            }
            const auto late = std::chrono::steady_clock::now() - m_clock.frameTime();
            pair.timestampUs = std::chrono::duration_cast<std::chrono::microseconds>(
                                   (std::chrono::system_clock::now() - late).time_since_epoch())
                                   .count();
        }
        const ImagePair &p = m_pairs[static_cast<std::size_t>(m_served++) % m_pairs.size()];
        pair.left = p.left; // shared, not copied: the pipeline only reads them
        pair.right = p.right;
        pair.origin = "memory";
        return pair;
    }
    void closeDevice() override { m_clock.cancel(); }

private:
    std::vector<ImagePair> m_pairs;
    long long m_count;
    long long m_served = 0;
    std::atomic<long long> m_skipped{0};
    PacedClock m_clock;
};

// One delivered frame's way, as the pipeline measured it.
struct FrameWay {
    long long sequence = 0;
    std::int64_t arrivalUs = 0;
    PipelineMeasurements m;
};

struct Run {
    std::vector<FrameWay> frames;
    double seconds = 0.0;
    long long dropped = 0; // replaced while waiting for processing
    long long skipped = 0; // passed over by the source, its grab late
    std::vector<std::pair<long long, double>> memory; // frames arrived, resident MiB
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
    if (v.empty())
        return 0.0;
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

double bareFps(const std::vector<ImagePair> &frames, long long count)
{
    auto bm = makeBareStereoBM(MatcherParameters{});
    cv::Mat out;
    const auto start = Clock::now();
    for (long long i = 0; i < count; ++i) {
        const ImagePair &f = frames[static_cast<std::size_t>(i) % frames.size()];
        bm->compute(f.left, f.right, out);
    }
    return double(count) / std::chrono::duration<double>(Clock::now() - start).count();
}

Run runPipeline(const std::vector<ImagePair> &frames, long long count, std::chrono::microseconds period,
                Pipeline::Delivery delivery, bool memoryReport)
{
    Pipeline pipeline;
    pipeline.setDelivery(delivery);
    (void)pipeline.setSettings(Settings{});
    pipeline.setSource(std::make_unique<MemorySource>(frames, count, period));
    Run run;
    run.frames.reserve(static_cast<std::size_t>(count));
    bool ended = false;
    QEventLoop loop;
    QObject::connect(&pipeline, &Pipeline::resultReady, &loop, [&](const PipelineResult &r) {
        if (r.decisionOnly)
            return;
        run.frames.push_back(FrameWay{r.frame.report.frame, r.frame.captureTimestampUs, r.measurements});
        run.dropped = r.measurements.droppedFrames;
        run.skipped = r.measurements.skippedFrames;
        const long long arrived = r.frame.report.frame + 1;
        if (memoryReport && (run.memory.empty() ? arrived >= 100 : arrived >= run.memory.back().first + 500))
            run.memory.emplace_back(arrived, residentMiB());
    });
    QObject::connect(&pipeline, &Pipeline::sourceEnded, &loop, [&] { ended = true; });
    QTimer idle;
    QObject::connect(&idle, &QTimer::timeout, &loop, [&] {
        if (ended && pipeline.isIdle())
            loop.quit();
    });
    idle.start(5);
    const auto start = Clock::now();
    pipeline.start();
    loop.exec();
    run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    pipeline.stop();
    return run;
}

// Latency against its bound, and where the time went.
void printLatency(const char *label, const std::vector<double> &latency, const std::vector<double> &bound,
                  const std::vector<FrameWay> &ways)
{
    long long within = 0;
    for (std::size_t i = 0; i < latency.size(); ++i)
        within += latency[i] <= bound[i] ? 1 : 0;
    std::vector<double> queued, processing, stages, delivery, excess;
    for (std::size_t i = 0; i < latency.size(); ++i)
        excess.push_back(latency[i] - bound[i]);
    for (const FrameWay &w : ways) {
        queued.push_back(w.m.queuedMs);
        processing.push_back(w.m.processingMs);
        stages.push_back(w.m.stagesMs);
        delivery.push_back(w.m.deliveryMs);
    }
    std::printf("  latency, %s: median %.1f ms, p99 %.1f ms; bound median %.1f ms, p99 %.1f ms; within the bound "
                "%.1f%% of %zu frames\n",
                label, median(latency), percentile(latency, 0.99), median(bound), percentile(bound, 0.99),
                100.0 * double(within) / double(latency.size()), latency.size());
    std::printf("    latency - bound: median %+.2f ms, p99 %+.2f ms\n", median(excess), percentile(excess, 0.99));
    std::printf("    medians: queued %.2f ms + processing %.2f ms (stages %.2f ms) + delivery %.2f ms; "
                "p99 queued %.2f ms, delivery %.2f ms\n",
                median(queued), median(processing), median(stages), median(delivery), percentile(queued, 0.99),
                percentile(delivery, 0.99));
}

void measureSize(const std::vector<ImagePair> &frames, long long freeFrames, double cameraFps, long long pacedFrames)
{
    const cv::Size size = frames.front().left.size();
    std::printf("%dx%d\n", size.width, size.height);

    // Free-running: every frame, each taken from the source when processing has room for it.
    std::vector<double> pipelineFps, bare, latency, bound;
    std::vector<FrameWay> ways;
    for (int i = 0; i < kRuns; ++i) {
        bare.push_back(bareFps(frames, freeFrames));
        const Run run = runPipeline(frames, freeFrames, std::chrono::microseconds(0), Pipeline::Delivery::EveryFrame, false);
        pipelineFps.push_back(double(run.frames.size()) / run.seconds);
        // The interval that follows a frame: it waited no longer, or the next would have been taken first.
        for (std::size_t k = 0; k + 1 < run.frames.size(); ++k) {
            const FrameWay &w = run.frames[k];
            const double interval = double(run.frames[k + 1].arrivalUs - w.arrivalUs) / 1000.0;
            latency.push_back(w.m.latencyMs);
            bound.push_back(w.m.stagesMs + interval);
            ways.push_back(w);
        }
    }
    std::printf("  throughput, free-running (%lld frames a run, %d runs): pipeline %s fps, bare StereoBM %s fps, "
                "ratio %s\n",
                freeFrames, kRuns, formatSpread(spreadOf(pipelineFps), 1).c_str(), formatSpread(spreadOf(bare), 1).c_str(),
                formatSpread(spreadOf(ratiosOf(pipelineFps, bare))).c_str());
    printLatency("free-running (bound: stages + the interval to the next arrival)", latency, bound, ways);

    // Paced like the camera: frames arrive at its rate whether or not processing is ready, the newest wins.
    const auto period = std::chrono::microseconds(static_cast<long long>(1e6 / cameraFps));
    const double periodMs = double(period.count()) / 1000.0;
    std::vector<double> resultFps, camera, droppedShare;
    latency.clear();
    bound.clear();
    ways.clear();
    for (int i = 0; i < kRuns; ++i) {
        const Run run = runPipeline(frames, pacedFrames, period, Pipeline::Delivery::LatestWins, false);
        resultFps.push_back(double(run.frames.size()) / run.seconds);
        camera.push_back(cameraFps);
        droppedShare.push_back(100.0 * double(run.dropped + run.skipped) / double(pacedFrames));
        for (const FrameWay &w : run.frames) {
            latency.push_back(w.m.latencyMs);
            bound.push_back(w.m.stagesMs + periodMs);
            ways.push_back(w);
        }
    }
    std::printf("  throughput, paced at %.0f fps (%lld frames a run, %d runs): results %s fps, of the camera's rate %s, "
                "frames dropped or skipped %s%%\n",
                cameraFps, pacedFrames, kRuns, formatSpread(spreadOf(resultFps), 1).c_str(),
                formatSpread(spreadOf(ratiosOf(resultFps, camera))).c_str(), formatSpread(spreadOf(droppedShare), 1).c_str());
    char label[96];
    std::snprintf(label, sizeof label, "paced (bound: stages + %.1f ms)", periodMs);
    printLatency(label, latency, bound, ways);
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
    std::printf("CPU: %s\n", cpuModel().c_str());
    std::printf("threaded pipeline vs bare cv::StereoBM::compute, 256 disparities, block 15, Bumblebee2 scenes; "
                "median [25th-75th percentile] over %d runs\n",
                kRuns);
    const auto vga = framesAt(raw, {640, 480});
    measureSize(vga, 100, 48.0, 150);
    measureSize(framesAt(raw, {1024, 768}), 40, 20.0, 80);

    const Run memory = runPipeline(vga, 2000, std::chrono::microseconds(1'000'000 / 48), Pipeline::Delivery::LatestWins, true);
    std::printf("resident memory, 640x480 paced at 48 fps, by frames arrived:");
    for (const auto &[n, mib] : memory.memory)
        std::printf("  %lld: %.1f MiB", n, mib);
    std::printf("\n");
    return 0;
}
