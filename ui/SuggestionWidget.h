#pragma once

#include "core/decision/Decision.h"
#include "core/teleop/SuggestionLink.h"

#include <QColor>
#include <QString>
#include <QWidget>

namespace stereoavoid {

// The suggestion, large and unmistakable: an arrow or the turn-around sign in its colour, the
// words under it, and the outcome of every method side by side with the selected one framed.
// With hysteresis the large symbol is the held suggestion (what the robot is told) and the raw
// one is named under it while they differ. A stop, from the operator's STOP, the watchdog or the
// decision itself (nothing known in any window, SPEC 4a), shows the one stop sign with its reason.
class SuggestionWidget : public QWidget
{
    Q_OBJECT

public:
    explicit SuggestionWidget(QWidget *parent = nullptr);

    void setDecisions(const Decisions &decisions, DecisionMethod selected);
    // No suggestion to give (no frame yet, the source failed): the symbol turns grey with why.
    void setUnavailable(const QString &why);
    void setTeleopState(const TeleopState &state);

    Direction suggestion() const { return m_decisions.of(m_selected); }
    // What the large symbol shows: the held suggestion when there is one, else the raw.
    Direction shownSuggestion() const;
    // The link tells the robot stop: the operator's STOP or the watchdog's.
    bool isStopped() const { return m_teleop.stopping(); }
    bool isOperatorStopped() const { return m_teleop.operatorStop; }
    // The stop sign is painted: the link stops the robot, or the shown suggestion is stop.
    bool showsStopSign() const;
    // The words under the symbol, as painted.
    QString caption() const;
    bool isAvailable() const { return m_available; }
    QSize sizeHint() const override { return {260, 230}; }
    QSize minimumSizeHint() const override { return {180, 160}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    Decisions m_decisions;
    DecisionMethod m_selected = DecisionMethod::Multi;
    bool m_available = false;
    TeleopState m_teleop;
    QString m_why = QStringLiteral("waiting for the first frame");
};

// Draws the symbol of a direction centred in `box`.
void paintDirectionSymbol(QPainter &painter, const QRectF &box, Direction direction, const QColor &color);
// A red octagon with STOP in it, centred in `box`: the one stop sign, whatever the reason.
void paintStopSymbol(QPainter &painter, const QRectF &box);
// The colour of the words beside the stop sign.
QColor stopSignColor();
// Why a decision says stop (SPEC 4a); the watchdog gives its own reason.
QString decidedStopReason();
// Why the robot stands while the operator's STOP is latched: "operator STOP".
QString operatorStopReason();

} // namespace stereoavoid
