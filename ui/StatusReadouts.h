#pragma once

#include "core/calibration/StereoCalibration.h"
#include "core/pipeline/Pipeline.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QPoint>

#include <deque>
#include <optional>
#include <string>

class QLabel;
class QStatusBar;

namespace stereoavoid {

// The operator window's two permanent status bar readouts: the disparity (and depth) under the
// cursor, and the frame rate over the last two seconds with the time of each stage of work, the
// wait for the source apart, the latency, the drops, the frames the camera skipped, and while
// recording the frames left out of it.
class StatusReadouts
{
    Q_DECLARE_TR_FUNCTIONS(StatusReadouts)

public:
    // Adds its labels to the bar, which owns them.
    explicit StatusReadouts(QStatusBar *bar);

    // A fresh result came (drawn or not): it counts for the frame rate.
    void countResult();
    void showMetrics(const PipelineResult &result);
    // The pixel under the cursor in the result on screen; cleared outside the map or without one.
    void showCursor(const std::optional<PipelineResult> &shown, QPoint pixel,
                    const std::optional<StereoCalibration> &calibration);

private:
    static QString stageLabel(const std::string &stage);

    QStatusBar *m_bar = nullptr;
    QLabel *m_cursor = nullptr;
    QLabel *m_metrics = nullptr;
    std::deque<qint64> m_resultTimes;
    QElapsedTimer m_clock;
};

} // namespace stereoavoid
