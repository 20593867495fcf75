#pragma once

#include "core/io/FrameReport.h"

#include <QWidget>

#include <array>
#include <optional>

class QLabel;

namespace stereoavoid {

class FractionBar;

// Per window: mean disparity (and distance), pixels above T, their fraction against r, how
// much of the window has a disparity at all (and how much lies in the blind band); under each
// window's name its known share q (SPEC 4a). An unknown window's title says so and its column is
// greyed: no decision method reads its numbers. Below, the share of floor pixels per window and the
// ground line: the mode and the mount in use, fitted or given (SPEC 4b).
class WindowStatsPanel : public QWidget
{
    Q_OBJECT

public:
    explicit WindowStatsPanel(QWidget *parent = nullptr);

    void setReport(const FrameReport &report);
    static QString groundText(const GroundOutcome &ground);

private:
    void setTitle(int window, std::optional<WindowSummary> summary, double minKnown);

    struct Column {
        QLabel *title = nullptr;
        QLabel *mean = nullptr;
        QLabel *above = nullptr;
        FractionBar *fraction = nullptr;
        QLabel *valid = nullptr;
        QLabel *floor = nullptr;
        bool unknown = false; // as the title shows it
    };
    std::array<Column, kWindowCount> m_columns{};
    QLabel *m_ground = nullptr;
};

} // namespace stereoavoid
