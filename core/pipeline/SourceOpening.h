#pragma once

#include "core/capture/SourceFactory.h"

#include <QObject>

#include <atomic>
#include <expected>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace stereoavoid {

// Opens a source on a thread of its own, so that a camera's enumeration, Format7 setup and
// factory calibration (seconds on a Bumblebee2) never freeze the window. The outcome comes back
// on the owner's thread; a cancelled opening's source is closed where it was opened.
class SourceOpening : public QObject
{
    Q_OBJECT

public:
    using Opened = std::expected<std::unique_ptr<FrameSource>, SourceError>;
    using Open = std::function<Opened()>;
    using Done = std::function<void(Opened)>;

    explicit SourceOpening(QObject *parent = nullptr);
    // Waits for openings still under way: a source never outlives the program half open.
    ~SourceOpening() override;

    // Runs `open` on another thread and `done` with its outcome on this object's thread, unless
    // cancelled first. An opening still under way is cancelled.
    void start(Open open, Done done);
    void cancel();
    bool isBusy() const { return m_busy; }

private:
    std::atomic<long long> m_generation{0};
    bool m_busy = false;
    std::mutex m_threadsMutex;
    std::vector<std::jthread> m_threads;
};

} // namespace stereoavoid
