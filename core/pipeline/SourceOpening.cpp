#include "core/pipeline/SourceOpening.h"

#include <QMetaObject>

namespace stereoavoid {

SourceOpening::SourceOpening(QObject *parent) : QObject(parent) {}

SourceOpening::~SourceOpening()
{
    cancel();
    const std::lock_guard lock(m_threadsMutex);
    m_threads.clear(); // joins
}

void SourceOpening::start(Open open, Done done)
{
    const long long generation = ++m_generation;
    m_busy = true;
    std::jthread worker([this, generation, open = std::move(open), done = std::move(done)]() mutable {
        auto outcome = std::make_shared<Opened>(open());
        if (generation != m_generation.load()) {
            if (*outcome)
                (**outcome)->close(); // cancelled meanwhile: nobody takes it
            return;
        }
        QMetaObject::invokeMethod(
            this,
            [this, generation, outcome, done = std::move(done)]() mutable {
                if (generation != m_generation.load()) {
                    if (*outcome)
                        (**outcome)->close();
                    return;
                }
                m_busy = false;
                done(std::move(*outcome));
            },
            Qt::QueuedConnection);
    });
    const std::lock_guard lock(m_threadsMutex);
    m_threads.push_back(std::move(worker));
}

void SourceOpening::cancel()
{
    ++m_generation;
    m_busy = false;
}

} // namespace stereoavoid
