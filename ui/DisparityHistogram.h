#pragma once

#include "core/decision/WindowHistogram.h"

#include <QColor>
#include <QWidget>

#include <array>

namespace stereoavoid {

// The disparity histograms of the three windows as three small plots stacked top to bottom
// (left, center, right), which on a narrow panel reads better than three overlapping curves.
// The plots share one x axis (0..maxDisparity px) and one linear y scale: the windows hold the
// same number of pixels, so bar heights compare across windows. Bins above T are drawn in the
// colour the disparity view tints those pixels with; a line marks T in each plot, and each plot
// gives the share of its pixels without a match.
class DisparityHistogram : public QWidget
{
    Q_OBJECT

public:
    explicit DisparityHistogram(QWidget *parent = nullptr);

    void setHistograms(const std::array<WindowHistogram, kWindowCount> &histograms, double maxDisparity,
                       double threshold);

    const std::array<WindowHistogram, kWindowCount> &histograms() const { return m_histograms; }
    double maxDisparity() const { return m_maxDisparity; }
    double threshold() const { return m_threshold; }

    // Geometry used for painting, in widget pixels.
    QRectF plotRect(int window) const;
    double xOfDisparity(double disparity) const;
    QColor barColor() const;         // bins at or below T
    static QColor aboveColor();      // bins above T
    QColor thresholdColor() const;   // the T line

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    std::array<WindowHistogram, kWindowCount> m_histograms;
    double m_maxDisparity = 255.0;
    double m_threshold = 120.0;
    bool m_hasData = false;
};

} // namespace stereoavoid
