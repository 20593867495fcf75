#pragma once

#include <QColor>
#include <QWidget>

namespace stereoavoid {

// A window's fraction of pixels above T as a horizontal bar, with a vertical mark at the rate
// r. The whole bar takes one colour that tells the outcome at a glance: green while the
// fraction is below r (the window goes, SPEC section 4), red at or above r (blocked), grey while
// disabled (an unknown window, SPEC 4a).
class FractionBar : public QWidget
{
    Q_OBJECT

public:
    explicit FractionBar(QWidget *parent = nullptr);

    void setValues(double fraction, double rate);
    double fraction() const { return m_fraction; }
    double rate() const { return m_rate; }
    bool blocked() const { return !(m_fraction < m_rate); }

    // The area the fraction 0..1 spans, in widget pixels; the r mark sits at
    // barRect().left() + rate * barRect().width().
    QRectF barRect() const;
    static QColor goColor();
    static QColor blockedColor();

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    double m_fraction = 0.0;
    double m_rate = 0.20;
};

} // namespace stereoavoid
