#pragma once

#include "core/FrameReport.h"

#include <QImage>
#include <QTransform>
#include <QWidget>

#include <optional>

namespace stereoavoid {

// Paints an image with the three decision windows over it (boundaries, labels, the blind band,
// pixels above T), under one image-to-widget transform.
class DisparityView : public QWidget
{
    Q_OBJECT

public:
    explicit DisparityView(QWidget *parent = nullptr);

    void setFrame(const QImage &image, const FrameReport &report);
    void setAboveMask(const QImage &mask); // Format_Alpha8, image size; empty to hide

    // Image pixel -> widget pixel, as used for painting.
    QTransform imageToWidget() const;
    QSize sizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    QImage m_image;
    QImage m_aboveTint;
    std::optional<FrameReport> m_report;
};

} // namespace stereoavoid
