#pragma once

#include "core/disparity/DisparityMap.h"

#include <QColor>
#include <QImage>

namespace stereoavoid {

// Colours a disparity map on a scale fixed to the search range (never min-max per frame, which
// flickers and misleads); pixels without a disparity get their own colour.
class DisparityColorizer
{
public:
    DisparityColorizer(double minDisparity, double maxDisparity);

    QImage colorize(const DisparityMap &map) const;
    QColor colorOf(double disparity) const;
    static QColor invalidColor() { return QColor(40, 40, 48); }

    double minDisparity() const { return m_min; }
    double maxDisparity() const { return m_max; }

private:
    double m_min;
    double m_max;
};

} // namespace stereoavoid
