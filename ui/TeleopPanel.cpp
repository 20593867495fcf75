#include "ui/TeleopPanel.h"

#include <QCheckBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

namespace stereoavoid {

namespace {

// The same ranges as --hold-frames, --hold-ms and --stale-ms.
constexpr int kMaxHoldFrames = 1000;
constexpr int kMaxMilliseconds = 60000;

QSpinBox *spin(QWidget *parent, const char *name, int maximum, int step, const QString &suffix, const QString &tip)
{
    auto *box = new QSpinBox(parent);
    box->setObjectName(QString::fromLatin1(name));
    box->setRange(0, maximum);
    box->setSingleStep(step);
    box->setSuffix(suffix);
    box->setSpecialValueText(QObject::tr("off"));
    box->setToolTip(tip);
    return box;
}

} // namespace

TeleopPanel::TeleopPanel(SuggestionLink &link, QWidget *parent) : QWidget(parent), m_link(link)
{
    setObjectName(QStringLiteral("teleopPanel"));
    auto *layout = new QVBoxLayout(this);
    auto *form = new QFormLayout;
    m_send = new QCheckBox(tr("Send suggestions over UDP"), this);
    m_send->setObjectName(QStringLiteral("udpEnabled"));
    m_send->setToolTip(tr("One JSON datagram per frame to the robot; nothing listens on a port"));
    form->addRow(m_send);
    m_target = new QLineEdit(QStringLiteral("127.0.0.1:5600"), this);
    m_target->setObjectName(QStringLiteral("udpTarget"));
    m_target->setToolTip(tr("HOST:PORT of the receiver"));
    form->addRow(tr("To"), m_target);
    m_holdFrames = spin(this, "holdFrames", kMaxHoldFrames, 1, tr(" frames"),
                        tr("A new direction must come this many frames in a row before the suggestion changes"));
    form->addRow(tr("Hold"), m_holdFrames);
    m_holdMs = spin(this, "holdMs", kMaxMilliseconds, 50, tr(" ms"),
                    tr("A new direction must last this long before the suggestion changes"));
    form->addRow(tr("Hold for"), m_holdMs);
    m_staleMs = spin(this, "staleMs", kMaxMilliseconds, 50, tr(" ms"),
                     tr("With no fresh result for this long the suggestion becomes STOP"));
    form->addRow(tr("Watchdog"), m_staleMs);
    layout->addLayout(form);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("teleopStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    auto *view = new QPushButton(tr("Teleoperation view"), this);
    view->setObjectName(QStringLiteral("teleopViewButton"));
    view->setToolTip(tr("Full screen: the image, the suggestion and the nearest obstacle (Ctrl+T; Esc leaves)"));
    layout->addWidget(view);
    layout->addStretch();

    connect(m_send, &QCheckBox::toggled, this, [this](bool on) {
        if (on)
            startStreaming(m_target->text());
        else
            stopStreaming();
    });
    // A new target takes effect when the operator is done typing.
    connect(m_target, &QLineEdit::editingFinished, this, [this] {
        if (m_link.isStreaming() && m_target->text().toStdString() != m_link.target())
            startStreaming(m_target->text());
    });
    for (QSpinBox *box : {m_holdFrames, m_holdMs, m_staleMs})
        connect(box, &QSpinBox::valueChanged, this, &TeleopPanel::applyOptions);
    connect(view, &QPushButton::clicked, this, &TeleopPanel::teleopViewRequested);
    connect(&m_link, &SuggestionLink::stateChanged, this, &TeleopPanel::updateStatus);
    connect(&m_link, &SuggestionLink::streamError, this, [this](const QString &message) {
        m_error = message;
        updateStatus();
    });
    setOptions(m_link.options());
}

void TeleopPanel::setOptions(const TeleopOptions &options)
{
    {
        const QSignalBlocker a(m_holdFrames), b(m_holdMs), c(m_staleMs);
        m_holdFrames->setValue(options.hold.holdFrames);
        m_holdMs->setValue(int(std::min<std::int64_t>(options.hold.holdMs, kMaxMilliseconds)));
        m_staleMs->setValue(int(std::min<std::int64_t>(options.staleMs, kMaxMilliseconds)));
    }
    applyOptions();
}

bool TeleopPanel::startStreaming(const QString &target)
{
    m_target->setText(target);
    auto started = m_link.startStreaming(target.trimmed().toStdString());
    m_error = started ? QString() : QString::fromStdString(started.error());
    if (!started)
        m_link.stopStreaming(); // a failed change of target must not keep sending to the old one
    {
        const QSignalBlocker block(m_send);
        m_send->setChecked(started.has_value());
    }
    updateStatus();
    return started.has_value();
}

void TeleopPanel::stopStreaming()
{
    m_link.stopStreaming();
    m_error.clear();
    {
        const QSignalBlocker block(m_send);
        m_send->setChecked(false);
    }
    updateStatus();
}

QString TeleopPanel::target() const
{
    return m_target->text();
}

void TeleopPanel::setTarget(const QString &target)
{
    m_target->setText(target);
}

QString TeleopPanel::statusText() const
{
    return m_status->text();
}

void TeleopPanel::applyOptions()
{
    m_link.setOptions(TeleopOptions{StabilizerOptions{m_holdFrames->value(), m_holdMs->value()}, m_staleMs->value()});
    updateStatus();
}

void TeleopPanel::updateStatus()
{
    QString text;
    if (!m_error.isEmpty())
        text = tr("Not sending: %1").arg(m_error);
    else if (m_link.isStreaming())
        text = tr("Sending to %1: %2 datagrams").arg(QString::fromStdString(m_link.target())).arg(m_link.datagramsSent());
    else
        text = tr("Not sending");
    if (m_link.state().stopped)
        text += tr("\nSTOP: %1").arg(m_link.state().reason);
    m_status->setText(text);
    // Called at every frame: the style sheet only when it changes, as setting one restyles.
    const QString style = m_error.isEmpty() ? QString() : QStringLiteral("color: #c82828;");
    if (m_status->styleSheet() != style)
        m_status->setStyleSheet(style);
}

} // namespace stereoavoid
