#pragma once

#include "core/settings/ParameterSweep.h"

#include <QImage>

#include <vector>

namespace stereoavoid {

// A bar per swept setting, stacked by how many frames went forward, left, right, turned around
// and stopped (nothing known), in the directions' colours, with a legend: readable at a glance.
QImage renderSweepPlot(const std::vector<SweepCount> &counts, const QString &title, QSize size = {1000, 560});

} // namespace stereoavoid
