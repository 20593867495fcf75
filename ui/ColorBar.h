#pragma once

#include "ui/DisparityColorizer.h"

#include <QImage>
#include <QWidget>

#include <optional>

namespace stereoavoid {

// The key of the disparity view: a vertical bar, largest disparity (nearest) at the top, coloured
// with DisparityColorizer::colorOf over the whole search range. It is fixed to that range,
// like the view, so a colour always means the same disparity. Below it a swatch in the colour
// of pixels without a match; a line marks T. Tick labels are in pixels of disparity and, once a
// calibration gives f B, in metres (Z = f B / d) beside them.
class ColorBar : public QWidget
{
    Q_OBJECT

public:
    explicit ColorBar(QWidget *parent = nullptr);

    void setRange(double minDisparity, double maxDisparity);
    void setThreshold(double t);
    // f (px) times B (m); std::nullopt (or a value that is not positive) hides the metres.
    void setDepthScale(std::optional<double> focalTimesBaseline);

    double minDisparity() const { return m_colorizer.minDisparity(); }
    double maxDisparity() const { return m_colorizer.maxDisparity(); }
    double threshold() const { return m_threshold; }
    std::optional<double> depthScale() const { return m_depthScale; }

    // Geometry used for painting, in widget pixels.
    QRectF barRect() const;
    QRectF invalidSwatchRect() const;
    double yOfDisparity(double disparity) const;
    // The text of a tick at `disparity`: "64 px", with depth "64 px  0.97 m" ("inf" at 0).
    QString tickLabel(double disparity) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    int labelX() const;
    void updateGradient(int rows);

    DisparityColorizer m_colorizer{0.0, 255.0};
    double m_threshold = 120.0;
    std::optional<double> m_depthScale;
    // One colour per device pixel row of the bar, rebuilt only when the range or height change.
    QImage m_gradient;
    bool m_gradientStale = true;
};

} // namespace stereoavoid
