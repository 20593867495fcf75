#pragma once

#include "core/io/FrameReport.h"

#include <QImage>
#include <QPainter>
#include <QTransform>
#include <QWidget>

#include <optional>

namespace stereoavoid {

// Paints an image with the three decision windows over it (boundaries, labels, the blind band,
// pixels above T), under one image-to-widget transform. A window the matcher could not see
// (unknown, SPEC 4a) is hatched grey with a dashed outline and is never drawn as the chosen one.
// Everything is drawn in the pixels of the processed map (the report's size): an image of another
// size (the full-size reference at a downscale) is scaled onto it, so windows, masks and the cursor
// lie on the same scene points in both views.
class WindowOverlayView : public QWidget
{
    Q_OBJECT

public:
    explicit WindowOverlayView(QWidget *parent = nullptr);

    void setFrame(const QImage &image, const FrameReport &report);
    void setAboveMask(const QImage &mask); // Format_Alpha8, the map's size; empty to hide
    void setFloorMask(const QImage &mask); // the same, for floor pixels (SPEC 4b): a quiet tint
    void setTitle(const QString &title);
    void setShowStatistics(bool show); // per-window labels: mean, count above T
    // The shared cursor, in map pixels; (-1, -1) hides it.
    void setCursorPosition(QPoint imagePixel);

    // The label of window k as painted when it fits: its name and mean (or "unknown (q 12 %)"),
    // and the share above T. Empty without a report.
    QStringList windowLabel(int window) const;

    // Map pixel -> widget pixel, as used for painting.
    QTransform imageToWidget() const;
    QSize sizeHint() const override;

signals:
    // The map pixel under the mouse, (-1, -1) when it leaves the image.
    void cursorMoved(QPoint imagePixel);

protected:
    void paintEvent(QPaintEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void leaveEvent(QEvent *event) override;

private:
    void drawTitle(QPainter &painter);
    void drawWindows(QPainter &painter);
    void drawLabels(QPainter &painter, const QTransform &transform);

    QString m_title;
    bool m_showStatistics = true;
    QPoint m_cursor{-1, -1};
    QImage m_image;
    QSize m_mapSize; // the processed map's size: the painter's coordinates
    QImage m_aboveTint;
    QImage m_floorTint;
    std::optional<FrameReport> m_report;
};

} // namespace stereoavoid
