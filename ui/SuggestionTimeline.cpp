#include "ui/SuggestionTimeline.h"

#include "ui/AxisTicks.h"
#include "ui/PlotPalette.h"

#include "ui/DirectionStyle.h"

#include <QPainter>

#include <algorithm>
#include <array>
#include <cmath>

namespace stereoavoid {

namespace {

constexpr std::array<DecisionMethod, 3> kMethods = {DecisionMethod::Mean, DecisionMethod::Threshold,
                                                    DecisionMethod::Multi};
constexpr double kRowGap = 4.0;

int rowIndex(DecisionMethod method) { return static_cast<int>(method); }

QFont boldFont(QFont font)
{
    font.setBold(true);
    return font;
}

} // namespace

SuggestionTimeline::SuggestionTimeline(QWidget *parent)
    : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

void SuggestionTimeline::addSample(qint64 timestampMs, const Decisions &decisions)
{
    if (!m_samples.empty() && timestampMs < m_samples.back().timestampMs)
        m_samples.clear();
    m_samples.push_back({timestampMs, decisions});
    dropOld();
    update();
}

void SuggestionTimeline::setSelectedMethod(DecisionMethod method)
{
    if (method == m_selected)
        return;
    m_selected = method;
    update();
}

void SuggestionTimeline::setSpan(std::chrono::milliseconds span)
{
    if (span.count() <= 0)
        return;
    m_span = span;
    dropOld();
    update();
}

void SuggestionTimeline::clear()
{
    m_samples.clear();
    update();
}

void SuggestionTimeline::dropOld()
{
    if (m_samples.empty())
        return;
    const qint64 start = m_samples.back().timestampMs - m_span.count();
    // The first sample still in view fills time back to its predecessor, so the predecessor
    // stays until its successor has left the view too.
    while (m_samples.size() >= 2 && m_samples[1].timestampMs <= start)
        m_samples.pop_front();
    while (m_samples.size() > static_cast<std::size_t>(kMaxSamples))
        m_samples.pop_front();
}

double SuggestionTimeline::labelWidth() const
{
    const QFontMetrics bold(boldFont(font()));
    double widest = 0.0;
    for (DecisionMethod method : kMethods)
        widest = std::max<double>(widest, bold.horizontalAdvance(QString::fromLatin1(toString(method).data())));
    return widest + 12.0;
}

double SuggestionTimeline::rowHeight() const { return QFontMetrics(font()).height() + 8.0; }

QRectF SuggestionTimeline::rowRect(DecisionMethod method) const
{
    return QRectF(1.0, 1.0 + rowIndex(method) * (rowHeight() + kRowGap), width() - 2.0, rowHeight());
}

QRectF SuggestionTimeline::stripRect(DecisionMethod method) const
{
    const QRectF row = rowRect(method);
    const double left = labelWidth();
    return QRectF(left, row.top() + 2.0, std::max(1.0, row.right() - 3.0 - left), row.height() - 4.0);
}

double SuggestionTimeline::xOfTime(qint64 timestampMs) const
{
    const QRectF strip = stripRect(DecisionMethod::Mean);
    const qint64 now = m_samples.empty() ? timestampMs : m_samples.back().timestampMs;
    const double age = static_cast<double>(now - timestampMs) / static_cast<double>(m_span.count());
    return strip.right() - age * strip.width();
}

QSize SuggestionTimeline::sizeHint() const
{
    const QFontMetrics metrics(font());
    const double rows = kMethods.size() * (rowHeight() + kRowGap);
    return {std::max(360, static_cast<int>(labelWidth()) + 300), static_cast<int>(rows + metrics.height() + 10.0)};
}

QSize SuggestionTimeline::minimumSizeHint() const
{
    return {static_cast<int>(labelWidth()) + 120, sizeHint().height()};
}

void SuggestionTimeline::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    const QFontMetrics metrics(font());
    const PlotPalette colours(*this);

    const qint64 now = m_samples.empty() ? 0 : m_samples.back().timestampMs;
    const qint64 start = now - m_span.count();
    const QFont symbolFont = boldFont(font());
    const QFontMetrics symbolMetrics(symbolFont);

    for (DecisionMethod method : kMethods) {
        const QRectF row = rowRect(method);
        const QRectF strip = stripRect(method);
        const bool selected = method == m_selected;

        if (selected) {
            QPen highlight(palette().color(QPalette::Highlight), 2.0);
            highlight.setCosmetic(true);
            painter.setPen(highlight);
            painter.setBrush(Qt::NoBrush);
            painter.drawRect(row.adjusted(1.0, 1.0, -1.0, -1.0));
        }
        painter.setFont(selected ? boldFont(font()) : font());
        painter.setPen(colours.text);
        painter.drawText(QRectF(row.left() + 6.0, row.top(), strip.left() - row.left() - 6.0, row.height()),
                         Qt::AlignLeft | Qt::AlignVCenter, QString::fromLatin1(toString(method).data()));

        painter.fillRect(strip, colours.base); // no data
        painter.setClipRect(strip);

        // Runs of one direction, split where the source fell silent for longer than a frame may.
        const auto fillsFrom = [this](std::size_t j) {
            const qint64 t = m_samples[j].timestampMs;
            const qint64 previous = j == 0 ? t : m_samples[j - 1].timestampMs;
            return std::max(previous, t - static_cast<qint64>(kMaxSampleGap.count()));
        };
        std::size_t i = 0;
        while (i < m_samples.size()) {
            const Direction direction = m_samples[i].decisions.of(method);
            const qint64 runStart = fillsFrom(i);
            const bool followsAnotherRun = i > 0 && runStart == m_samples[i - 1].timestampMs;
            std::size_t j = i + 1;
            while (j < m_samples.size() && m_samples[j].decisions.of(method) == direction
                   && fillsFrom(j) == m_samples[j - 1].timestampMs)
                ++j;
            const qint64 runEnd = m_samples[j - 1].timestampMs;
            i = j;
            if (runEnd <= start)
                continue;
            const double x1 = xOfTime(runEnd);
            const double x0 = std::min(xOfTime(std::max(runStart, start)), x1 - 2.0); // a lone sample still shows
            const QRectF segment(x0, strip.top(), x1 - x0, strip.height());
            painter.fillRect(segment, directionColor(direction));
            // A change of direction starts after a thin gap, so that left after right (one
            // colour) and rapid alternation both show.
            if (followsAnotherRun && runStart > start)
                painter.fillRect(QRectF(std::round(x0), strip.top(), 1.0, strip.height()), colours.base);
            const QString symbol = directionSymbol(direction);
            if (segment.width() >= symbolMetrics.horizontalAdvance(symbol) + 8.0) {
                painter.setFont(symbolFont);
                // Dark on the light colours, white on stop's dark purple.
                painter.setPen(directionColor(direction).lightness() < 110 ? QColor(Qt::white) : QColor(20, 20, 20));
                painter.drawText(segment, Qt::AlignCenter, symbol);
            }
        }
        painter.setClipping(false);
        colours.drawFrame(painter, strip);
    }

    // Time axis: "now" at the right, whole seconds back from it; labels that would collide are
    // left out.
    painter.setFont(font());
    const QRectF lastRow = rowRect(DecisionMethod::Multi);
    const QRectF strip = stripRect(DecisionMethod::Multi);
    const double axisTop = lastRow.bottom() + 3.0;
    const QString nowLabel = tr("now");
    const double nowWidth = metrics.horizontalAdvance(nowLabel);
    painter.setPen(colours.text);
    painter.drawText(QRectF(strip.right() - nowWidth, axisTop + 3.0, nowWidth, metrics.height()),
                     Qt::AlignRight | Qt::AlignTop, nowLabel);
    double leftmostLabel = strip.right() - nowWidth;
    const double spanSeconds = static_cast<double>(m_span.count()) / 1000.0;
    const double labelWidth = metrics.horizontalAdvance(QStringLiteral("-00 s")) + 12.0;
    const double stepSeconds = niceStep(spanSeconds / std::max(1.0, std::floor(strip.width() / labelWidth)));
    for (double k = 1.0; k * stepSeconds <= spanSeconds + 1e-9; k += 1.0) {
        const double seconds = k * stepSeconds;
        const double x = strip.right() - seconds / spanSeconds * strip.width();
        painter.setPen(colours.tick);
        painter.drawLine(QPointF(x, axisTop), QPointF(x, axisTop + 3.0));
        const QString label = QStringLiteral("-%1 s").arg(QString::number(seconds, 'g', 4));
        const double w = metrics.horizontalAdvance(label);
        const QRectF box(std::max(0.0, x - w / 2.0), axisTop + 3.0, w, metrics.height());
        if (box.right() + 4.0 > leftmostLabel)
            continue;
        painter.setPen(colours.text);
        painter.drawText(box, Qt::AlignCenter, label);
        leftmostLabel = box.left();
    }
}

} // namespace stereoavoid
