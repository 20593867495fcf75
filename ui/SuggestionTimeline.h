#pragma once

#include "core/decision/Decision.h"

#include <QWidget>

#include <chrono>
#include <deque>

namespace stereoavoid {

// The last seconds of suggestions of every method, one row each (mean, threshold, multi), so
// that hesitation shows: each change of direction starts a new segment with a thin gap, and
// left and right (one colour in DirectionStyle) are told apart by their arrow where a segment
// is wide enough; stop (nothing known in any window) has its own colour and square. The strip
// holds the outcomes only: which window was unknown is in the views and the statistics. Each sample fills the time since the previous one, so the newest suggestion
// is at "now" (the right edge) at once. Time is that of the newest sample, not the wall clock:
// a paused or replayed source keeps its picture.
class SuggestionTimeline : public QWidget
{
    Q_OBJECT

public:
    explicit SuggestionTimeline(QWidget *parent = nullptr);

    // A timestamp older than the newest sample means a new run (a replay restarted): the
    // strip starts over.
    void addSample(qint64 timestampMs, const Decisions &decisions);
    void setSelectedMethod(DecisionMethod method);
    void setSpan(std::chrono::milliseconds span);
    void clear();

    DecisionMethod selectedMethod() const { return m_selected; }
    std::chrono::milliseconds span() const { return m_span; }
    int sampleCount() const { return static_cast<int>(m_samples.size()); }

    // Geometry used for painting, in widget pixels. Rows are in the order of DecisionMethod.
    QRectF rowRect(DecisionMethod method) const;   // label and strip
    QRectF stripRect(DecisionMethod method) const; // the segments only
    double xOfTime(qint64 timestampMs) const;      // relative to the newest sample

    // Longest time one sample may fill: a longer silence from the source shows as no data.
    static constexpr std::chrono::milliseconds kMaxSampleGap{2000};
    // A hard bound besides the span, should a source send a burst of samples.
    static constexpr int kMaxSamples = 4096;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    struct Sample {
        qint64 timestampMs;
        Decisions decisions;
    };

    void dropOld();
    double labelWidth() const;
    double rowHeight() const;

    std::deque<Sample> m_samples;
    std::chrono::milliseconds m_span{20000};
    DecisionMethod m_selected = DecisionMethod::Multi;
};

} // namespace stereoavoid
