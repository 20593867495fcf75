#pragma once

#include "core/pipeline/Pipeline.h"

#include <QObject>
#include <QTimer>

#include <functional>

namespace stereoavoid {

// The end of a run over files: calls `done` once the source has ended and the pipeline has
// handled every frame it gave. Polled, because sourceEnded comes before the last results.
class SourceEndWatch
{
public:
    SourceEndWatch(Pipeline &pipeline, std::function<void()> done)
    {
        // The timer is the connections' context: they end with the watch.
        QObject::connect(&pipeline, &Pipeline::sourceEnded, &m_idleCheck, [this] { m_ended = true; });
        QObject::connect(&m_idleCheck, &QTimer::timeout, &m_idleCheck, [this, &pipeline, done = std::move(done)] {
            if (m_ended && pipeline.isIdle() && pipeline.isRunning())
                done();
        });
        m_idleCheck.start(20);
    }
    SourceEndWatch(const SourceEndWatch &) = delete;
    SourceEndWatch &operator=(const SourceEndWatch &) = delete;

private:
    bool m_ended = false;
    QTimer m_idleCheck;
};

} // namespace stereoavoid
