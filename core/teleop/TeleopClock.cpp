#include "core/teleop/TeleopClock.h"

#include <QDateTime>
#include <QElapsedTimer>

namespace stereoavoid {

TeleopClock TeleopClock::system()
{
    return TeleopClock{[] {
                           // QElapsedTimer's clock is monotonic; its epoch is of no interest.
                           QElapsedTimer now;
                           now.start();
                           return static_cast<std::int64_t>(now.msecsSinceReference());
                       },
                       [] { return static_cast<std::int64_t>(QDateTime::currentMSecsSinceEpoch()); }};
}

} // namespace stereoavoid
