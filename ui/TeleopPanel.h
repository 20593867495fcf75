#pragma once

#include "core/teleop/SuggestionLink.h"

#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace stereoavoid {

// The teleoperation settings beside the views: the suggestion stream (off until the operator
// turns it on), the hold, the watchdog, and the way into the teleoperation view. It drives the
// link it is given.
class TeleopPanel : public QWidget
{
    Q_OBJECT

public:
    explicit TeleopPanel(SuggestionLink &link, QWidget *parent = nullptr);

    // The values shown, applied to the link (out-of-range values are clamped to the controls').
    void setOptions(const TeleopOptions &options);
    // Turns the stream on to `target`; an error is shown, and the stream stays off.
    bool startStreaming(const QString &target);
    void stopStreaming();
    QString target() const;
    // The target shown, used the next time the stream is turned on.
    void setTarget(const QString &target);
    QString statusText() const;
    // Why the stream could not start or send; empty when all went well.
    const QString &lastError() const { return m_error; }

signals:
    void teleopViewRequested();

private:
    void applyOptions();
    void updateStatus();

    SuggestionLink &m_link;
    QCheckBox *m_send = nullptr;
    QLineEdit *m_target = nullptr;
    QSpinBox *m_holdFrames = nullptr;
    QSpinBox *m_holdMs = nullptr;
    QSpinBox *m_staleMs = nullptr;
    QLabel *m_status = nullptr;
    QString m_error;
};

} // namespace stereoavoid
