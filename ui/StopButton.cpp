#include "ui/StopButton.h"

#include "ui/OperatorKeys.h"

#include <algorithm>

namespace stereoavoid {

StopButton::StopButton(QWidget *parent) : QPushButton(parent)
{
    setObjectName(QStringLiteral("stopButton"));
    setFocusPolicy(Qt::NoFocus);
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    connect(this, &QPushButton::clicked, this, [this] {
        if (m_latched)
            emit releaseRequested();
        else
            emit stopRequested();
    });
    restyle();
}

QString StopButton::freeText()
{
    return tr("STOP (%1)").arg(OperatorKeys::text(OperatorKeys::stop().constFirst()));
}

QString StopButton::latchedText()
{
    return tr("STOPPED \u2013 release (%1)").arg(OperatorKeys::text(OperatorKeys::release()));
}

void StopButton::setLatched(bool latched)
{
    if (latched == m_latched)
        return;
    m_latched = latched;
    restyle();
}

void StopButton::setTextPixels(int pixels)
{
    pixels = std::max(8, pixels);
    if (pixels == m_textPixels)
        return;
    m_textPixels = pixels;
    restyle();
}

void StopButton::restyle()
{
    setText(m_latched ? latchedText() : freeText());
    setToolTip(m_latched ? tr("The robot is told stop every 100 ms until you release it: click, or %1")
                               .arg(OperatorKeys::text(OperatorKeys::release()))
                         : tr("Operator STOP (%1, wherever the focus is): the robot is told stop every 100 ms, "
                              "whatever the results, until you release it")
                               .arg(OperatorKeys::text(OperatorKeys::stop().constFirst())));
    // Free: a red button to press. Latched: darker, framed in yellow, saying what releases it.
    setMinimumHeight(m_textPixels * 2 + 6);
    setStyleSheet(QStringLiteral("QPushButton { background: %1; color: white; font-weight: bold; font-size: %2px;"
                                 " border: %3px solid %4; border-radius: 6px; padding: 4px 18px; }"
                                 "QPushButton:pressed { background: #5a0010; }")
                      .arg(m_latched ? QStringLiteral("#7a0010") : QStringLiteral("#d01020"))
                      .arg(m_textPixels)
                      .arg(m_latched ? 4 : 2)
                      .arg(m_latched ? QStringLiteral("#ffd400") : QStringLiteral("#ffffff")));
}

} // namespace stereoavoid
