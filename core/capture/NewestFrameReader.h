#pragma once

#include <opencv2/core.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <expected>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace stereoavoid {

// Runs a device's blocking read on a thread of its own and keeps only the newest frame, so that a
// consumer never waits for the device longer than it asked and stopping never waits at all.
// For devices whose read cannot be interrupted (OpenCV's V4L2 capture waits in select() for up to
// 10 s): stop() returns at once; the thread finishes the read under way, calls `release` and ends
// by itself, holding what it needs. Frames read while nobody waited are counted as skipped.
// A frame's capture time is when its read returned, not when it was taken: the time it waited
// here for the consumer is part of its latency.
class NewestFrameReader
{
public:
    // Blocks until the device has a frame; an error ends the reading (the device is then released).
    using Read = std::function<std::expected<cv::Mat, std::string>()>;
    using Release = std::function<void()>;

    struct Result {
        enum class Kind { Frame, Timeout, Stopped, Failed };
        Kind kind = Kind::Timeout;
        cv::Mat frame;
        std::int64_t readAtUs = 0; // when the read returned: microseconds since the Unix epoch (system clock)
        std::string error;         // for Failed
    };

    NewestFrameReader(Read read, Release release);
    ~NewestFrameReader(); // stop(): never waits for the device
    NewestFrameReader(const NewestFrameReader &) = delete;
    NewestFrameReader &operator=(const NewestFrameReader &) = delete;

    // The newest frame not yet taken, waiting up to `timeout` for one.
    Result waitForNewest(std::chrono::milliseconds timeout);
    // Ends every wait at once; the device is released when its read returns.
    void stop();
    long long framesSkipped() const;
    long long framesRead() const;

private:
    struct Shared {
        mutable std::mutex mutex;
        std::condition_variable changed;
        std::optional<cv::Mat> newest;
        std::int64_t newestReadAtUs = 0;
        std::optional<std::string> error;
        bool stopping = false;
        long long read = 0;
        long long skipped = 0;
    };
    static void run(std::shared_ptr<Shared> shared, Read read, Release release);

    std::shared_ptr<Shared> m_shared;
};

} // namespace stereoavoid
