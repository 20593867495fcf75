#pragma once

#include <QWidget>

#include <optional>

namespace stereoavoid {

class ColorBar;
class WindowOverlayView;

// The reference and the disparity view, laid out so that they show the same image at one scale:
// both get cells of exactly the same size, so that a pixel of the reference is level with (side by
// side) or above (stacked) the same pixel of the disparity map. The colour bar is the disparity's
// key and sits beside the disparity view, outside both cells. Side by side or stacked is the
// operator's choice, or else whichever shows the images larger in the room there is.
class ViewPair : public QWidget
{
    Q_OBJECT

public:
    explicit ViewPair(QWidget *parent = nullptr);

    WindowOverlayView *referenceView() const { return m_reference; }
    WindowOverlayView *disparityView() const { return m_disparity; }
    ColorBar *colorBar() const { return m_colorBar; }

    // true: stacked, false: side by side, std::nullopt: whichever shows the images larger.
    void setArrangement(std::optional<bool> stacked);
    std::optional<bool> arrangement() const { return m_chosen; }
    bool isStacked() const { return m_stacked; }
    // The images' size, for the choice of the arrangement (640x480 until told).
    void setImageSize(QSize size);

    // The scale at which an image of the given size is shown in one cell, for either arrangement.
    double scaleFor(bool stacked) const;
    QSize minimumSizeHint() const override;
    QSize sizeHint() const override;

signals:
    void stackedChanged(bool stacked);

protected:
    bool event(QEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;

private:
    struct Cells {
        QRect reference, disparity, colorBar;
    };
    Cells cellsFor(bool stacked) const;
    void place();

    WindowOverlayView *m_reference = nullptr;
    WindowOverlayView *m_disparity = nullptr;
    ColorBar *m_colorBar = nullptr;
    std::optional<bool> m_chosen;
    bool m_stacked = true;
    QSize m_imageSize{640, 480};
};

} // namespace stereoavoid
