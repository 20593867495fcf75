#pragma once

#include "core/io/FrameReport.h"
#include "core/teleop/SuggestionLink.h"

#include <QImage>
#include <QWidget>

#include <optional>

namespace stereoavoid {

// The operator's driving display, meant for full screen: the reference image with the three
// windows (an unknown one hatched grey, SPEC 4a), the suggestion the robot is told (or STOP and
// why: the watchdog, or nothing known in any window), the raw one while a hold keeps them apart,
// and the distance to the nearest obstacle in the centre window (metres with a
// calibration, disparity without). Esc leaves it; F11 toggles full screen.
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
    QSize sizeHint() const override { return {960, 600}; }

protected:
    void paintEvent(QPaintEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;

private:
    // What the robot is told, the stop of the watchdog included; none before the first result.
    std::optional<Direction> shownDirection() const;

    QImage m_reference;
    std::optional<FrameReport> m_report;
    std::optional<double> m_nearestDisparity;
    std::optional<double> m_nearestMetres;
    TeleopState m_teleop;
    QString m_status;
    QString m_why = QStringLiteral("waiting for the first frame");
};

} // namespace stereoavoid
