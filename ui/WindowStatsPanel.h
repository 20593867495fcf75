#pragma once

#include "core/io/FrameReport.h"

#include <QWidget>

#include <array>

class QLabel;

namespace stereoavoid {

class FractionBar;

// Per window: mean disparity (and distance), pixels above T, their fraction against r, and how
// much of the window has a disparity at all (and how much lies in the blind band).
class WindowStatsPanel : public QWidget
{
    Q_OBJECT

public:
    explicit WindowStatsPanel(QWidget *parent = nullptr);

    void setReport(const FrameReport &report);

private:
    struct Column {
        QLabel *mean = nullptr;
        QLabel *above = nullptr;
        FractionBar *fraction = nullptr;
        QLabel *valid = nullptr;
    };
    std::array<Column, kWindowCount> m_columns{};
};

} // namespace stereoavoid
