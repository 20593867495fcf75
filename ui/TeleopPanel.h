#pragma once

#include "core/teleop/SuggestionLink.h"
#include "core/teleop/TeleopClock.h"

#include <QTimer>
#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace stereoavoid {

// The teleoperation settings beside the views: the suggestion stream (off until the operator
// turns it on), what the robot was last told and how long ago, the hold, the watchdog (always on,
// 50 to 10000 ms), and the way into the teleoperation view. It drives the link it is given.
class TeleopPanel : public QWidget
{
    Q_OBJECT

public:
    explicit TeleopPanel(SuggestionLink &link, QWidget *parent = nullptr);

    // The values shown, applied to the link: out-of-range values are clamped to the controls',
    // and a watchdog of 0 or less (the old "off") becomes the default 500 ms.
    void setOptions(const TeleopOptions &options);
    // Turns the stream on to `target`; an error is shown, and the stream stays off.
    bool startStreaming(const QString &target);
    void stopStreaming();
    QString target() const;
    // The target shown, used the next time the stream is turned on.
    void setTarget(const QString &target);
    // The stream's state: "Not sending", or "Sending to HOST:PORT" and what the robot was last
    // told; then the STOP in force, if any.
    QString statusText() const;
    // "Robot told: STOP (operator) · datagram 1234 · 0.08 s ago", or "Not sending".
    QString robotToldText() const;
    // Why the stream could not start or send; empty when all went well.
    const QString &lastError() const { return m_error; }
    // The clock for "… s ago": the link's own (the system's unless a test scripts it).
    void setClock(TeleopClock clock);

signals:
    void teleopViewRequested();

private:
    void applyOptions();
    void updateStatus();

    SuggestionLink &m_link;
    TeleopClock m_clock = TeleopClock::system();
    QCheckBox *m_send = nullptr;
    QLineEdit *m_target = nullptr;
    QSpinBox *m_holdFrames = nullptr;
    QSpinBox *m_holdMs = nullptr;
    QSpinBox *m_staleMs = nullptr;
    QLabel *m_status = nullptr;
    QString m_error;
    QTimer m_age; // "… s ago" grows while nothing is sent
};

} // namespace stereoavoid
