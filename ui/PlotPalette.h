#pragma once

#include <QColor>
#include <QPainter>
#include <QPalette>
#include <QPen>
#include <QRectF>
#include <QWidget>

namespace stereoavoid {

// The colours and pens of the small plots (histogram, timeline, colour bar), from the widget's
// palette so that they follow the theme. Pens are cosmetic: one pixel at any scale.
struct PlotPalette {
    QColor text;
    QColor base;
    QPen frame;
    QPen tick;

    explicit PlotPalette(const QWidget &widget)
        : text(widget.palette().color(QPalette::WindowText))
        , base(widget.palette().color(QPalette::Base))
        , frame(widget.palette().color(QPalette::Mid), 1.0)
        , tick(text, 1.0)
    {
        frame.setCosmetic(true);
        tick.setCosmetic(true);
    }

    // The frame just outside `plot`, so that it covers none of the plot's pixels.
    void drawFrame(QPainter &painter, const QRectF &plot) const
    {
        painter.setPen(frame);
        painter.setBrush(Qt::NoBrush);
        painter.drawRect(plot.adjusted(-0.5, -0.5, 0.5, 0.5));
    }
};

} // namespace stereoavoid
