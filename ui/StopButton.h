#pragma once

#include <QPushButton>

namespace stereoavoid {

// The operator's STOP: a big red button. Free, a click asks for the STOP; latched, it reads
// "STOPPED – release (Ctrl+R)" and a click asks for the release, a deliberate second act. It shows
// the link's state as it is given (setLatched), never a guess of its own. It takes no keyboard
// focus, so that Space or Enter meant for something else can never release it.
class StopButton : public QPushButton
{
    Q_OBJECT

public:
    explicit StopButton(QWidget *parent = nullptr);

    void setLatched(bool latched);
    bool isLatched() const { return m_latched; }
    // The words' size in pixels (17 in the window; the teleoperation view sizes them to its button).
    void setTextPixels(int pixels);

    // The words on it, free and latched.
    static QString freeText();
    static QString latchedText();

signals:
    void stopRequested();
    void releaseRequested();

private:
    void restyle();

    bool m_latched = false;
    int m_textPixels = 17;
};

} // namespace stereoavoid
