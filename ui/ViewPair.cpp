#include "ui/ViewPair.h"

#include "ui/ColorBar.h"
#include "ui/WindowOverlayView.h"

#include <QEvent>
#include <QResizeEvent>

#include <algorithm>

namespace stereoavoid {

namespace {

constexpr int kGap = 4; // between the cells, and between a cell and the colour bar

} // namespace

ViewPair::ViewPair(QWidget *parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("viewPair"));
    m_reference = new WindowOverlayView(this);
    m_reference->setObjectName(QStringLiteral("referenceView"));
    m_disparity = new WindowOverlayView(this);
    m_disparity->setObjectName(QStringLiteral("disparityView"));
    m_colorBar = new ColorBar(this);
    m_colorBar->setObjectName(QStringLiteral("colorBar"));
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void ViewPair::setArrangement(std::optional<bool> stacked)
{
    m_chosen = stacked;
    updateGeometry(); // the minimum depends on it
    place();
}

void ViewPair::setImageSize(QSize size)
{
    if (size.isEmpty() || size == m_imageSize)
        return;
    m_imageSize = size;
    place();
}

ViewPair::Cells ViewPair::cellsFor(bool stacked) const
{
    const int bar = m_colorBar->sizeHint().width();
    const int w = width();
    const int h = height();
    Cells c;
    if (stacked) {
        // One column of two equal cells; the bar beside the lower one, the disparity view.
        const QSize cell(std::max(1, w - bar - kGap), std::max(1, (h - kGap) / 2));
        c.reference = QRect(QPoint(0, 0), cell);
        c.disparity = QRect(QPoint(0, cell.height() + kGap), cell);
        c.colorBar = QRect(c.disparity.right() + 1 + kGap, c.disparity.top(), bar, cell.height());
    } else {
        // Two equal cells in a row; the bar at the right, beside the disparity view.
        const QSize cell(std::max(1, (w - bar - 2 * kGap) / 2), std::max(1, h));
        c.reference = QRect(QPoint(0, 0), cell);
        c.disparity = QRect(QPoint(cell.width() + kGap, 0), cell);
        c.colorBar = QRect(c.disparity.right() + 1 + kGap, 0, bar, cell.height());
    }
    return c;
}

double ViewPair::scaleFor(bool stacked) const
{
    const QSize cell = cellsFor(stacked).reference.size();
    return std::min(cell.width() / double(m_imageSize.width()), cell.height() / double(m_imageSize.height()));
}

void ViewPair::place()
{
    // Side by side only where it shows the images larger: on a wide room.
    const bool stacked = m_chosen.value_or(scaleFor(true) >= scaleFor(false));
    const Cells c = cellsFor(stacked);
    m_reference->setGeometry(c.reference);
    m_disparity->setGeometry(c.disparity);
    m_colorBar->setGeometry(c.colorBar);
    if (stacked != m_stacked) {
        m_stacked = stacked;
        emit stackedChanged(stacked);
    }
}

QSize ViewPair::minimumSizeHint() const
{
    const QSize view = m_reference->minimumSize();
    const QSize bar = m_colorBar->minimumSizeHint();
    const QSize stacked(view.width() + kGap + bar.width(), std::max(2 * view.height() + kGap, view.height() + kGap + bar.height()));
    const QSize sideBySide(2 * view.width() + 2 * kGap + bar.width(), std::max(view.height(), bar.height()));
    // Left to choose, it stacks where side by side does not fit: the smaller minimum.
    return m_chosen == false ? sideBySide : stacked;
}

QSize ViewPair::sizeHint() const
{
    return {2 * m_imageSize.width() + 2 * kGap + m_colorBar->sizeHint().width(), m_imageSize.height()};
}

bool ViewPair::event(QEvent *event)
{
    // The colour bar grew or shrank (metres shown or not): the cells follow.
    if (event->type() == QEvent::LayoutRequest) {
        updateGeometry();
        place();
    }
    return QWidget::event(event);
}

void ViewPair::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    place();
}

} // namespace stereoavoid
