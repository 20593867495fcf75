#pragma once

#include "core/io/FrameReport.h"
#include "core/teleop/SuggestionLink.h"

#include <QImage>
#include <QWidget>

#include <optional>

class QPushButton;

namespace stereoavoid {

class StopButton;

// The operator's driving display, meant for full screen: the reference image with the three
// windows (an unknown one hatched grey, SPEC 4a), the suggestion the robot is told (or STOP and
// why: the operator's STOP, the watchdog, or nothing known in any window), the raw one while a
// hold keeps them apart, and the distance to the nearest obstacle in the centre window (metres
// with a calibration, disparity without). A large STOP button under the suggestion asks for the
// operator's STOP and, once latched, for its release; the window's Escape and Ctrl+R work here
// too. Escape never leaves the view: the Leave button or Ctrl+T does. F11 toggles full screen.
class TeleopView : public QWidget
{
    Q_OBJECT

public:
    explicit TeleopView(QWidget *parent = nullptr);

    void setFrame(const QImage &reference, const FrameReport &report);
    // The nearest obstacle ahead as a disparity (none: too little is known there) and, with a
    // calibration, its distance.
    void setNearestObstacle(std::optional<double> disparity, std::optional<double> metres);
    void setTeleopState(const TeleopState &state);
    // A small line for the source, the rate and the stream.
    void setStatusLine(const QString &text);
    void clear(const QString &why);

    // The texts as painted.
    QString suggestionText() const;
    QString distanceText() const;
    // Why the stop sign is up; empty while it is not.
    QString stopReason() const;
    // The centre window holds something nearer than T.
    bool obstacleAhead() const;
    StopButton *stopButton() const { return m_stop; }
    QPushButton *leaveButton() const { return m_leave; }
    QSize sizeHint() const override { return {960, 600}; }

signals:
    // The STOP button, free: latch the operator's STOP; latched: release it.
    void stopRequested();
    void releaseRequested();
    // The operator left the view (Leave, Ctrl+T, or the window closed).
    void closed();

protected:
    void closeEvent(QCloseEvent *event) override;
    void paintEvent(QPaintEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;

private:
    // Where each part goes, for painting and for the buttons.
    struct Layout {
        QRectF imageArea, distanceBox, column, stop, leave;
    };
    Layout layoutFor(const QRectF &area) const;
    // What the robot is told, the link's stops included; none before the first result.
    std::optional<Direction> shownDirection() const;

    QImage m_reference;
    std::optional<FrameReport> m_report;
    std::optional<double> m_nearestDisparity;
    std::optional<double> m_nearestMetres;
    TeleopState m_teleop;
    QString m_status;
    QString m_why = QStringLiteral("waiting for the first frame");
    StopButton *m_stop = nullptr;
    QPushButton *m_leave = nullptr;
};

} // namespace stereoavoid
