#pragma once

#include "core/pipeline/Pipeline.h"

#include <QObject>
#include <QTimer>

#include <functional>
#include <optional>

namespace stereoavoid {

// The end of a run over files: calls `done` once the source has ended, or (when errors end the
// run) failed, and the pipeline has handled every frame it gave before. Polled, because
// sourceEnded and errorOccurred come before the last results. A failure pauses capture, so that
// the run ends with the frames before it; `done` gets the first failure's message.
class SourceEndWatch
{
public:
    using Done = std::function<void(const std::optional<QString> &failure)>;

    SourceEndWatch(Pipeline &pipeline, Done done, bool errorsEndTheRun = true)
    {
        // The timer is the connections' context: they end with the watch.
        QObject::connect(&pipeline, &Pipeline::sourceEnded, &m_idleCheck, [this] { m_ended = true; });
        if (errorsEndTheRun) {
            QObject::connect(&pipeline, &Pipeline::errorOccurred, &m_idleCheck, [this, &pipeline](const QString &message) {
                if (m_failure || !pipeline.isRunning())
                    return;
                m_failure = message;
                pipeline.pause();
            });
        }
        QObject::connect(&m_idleCheck, &QTimer::timeout, &m_idleCheck, [this, &pipeline, done = std::move(done)] {
            if ((m_ended || m_failure) && pipeline.isIdle() && pipeline.isRunning() && !m_done) {
                m_done = true;
                done(m_failure);
            }
        });
        m_idleCheck.start(20);
    }
    SourceEndWatch(const SourceEndWatch &) = delete;
    SourceEndWatch &operator=(const SourceEndWatch &) = delete;

    // An error has ended the run; its last frames may still be on their way.
    bool hasFailed() const { return m_failure.has_value(); }

private:
    bool m_ended = false;
    bool m_done = false;
    std::optional<QString> m_failure;
    QTimer m_idleCheck;
};

} // namespace stereoavoid
