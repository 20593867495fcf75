#include "ui/TeleopPanel.h"

#include "ui/OperatorKeys.h"

#include <QCheckBox>
#include <QDateTime>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>

namespace stereoavoid {

namespace {

// The same ranges as --hold-frames, --hold-ms and --stale-ms.
constexpr int kMaxHoldFrames = 1000;
constexpr int kMaxMilliseconds = 60000;
constexpr int kAgeRefreshMs = 200;

QSpinBox *spin(QWidget *parent, const char *name, int minimum, int maximum, int step, const QString &suffix,
               const QString &tip)
{
    auto *box = new QSpinBox(parent);
    box->setObjectName(QString::fromLatin1(name));
    box->setRange(minimum, maximum);
    box->setSingleStep(step);
    box->setSuffix(suffix);
    box->setToolTip(tip);
    return box;
}

// "STOP (operator)", "STOP (no fresh result for 612 ms)", "FORWARD".
QString toldWords(const SentDatagram &sent)
{
    QString words = QString::fromStdString(sent.suggestion).toUpper();
    if (sent.reason.empty())
        return words;
    const QString reason = QString::fromStdString(sent.reason);
    return QStringLiteral("%1 (%2)").arg(words, sent.reason == kOperatorStopReason ? QObject::tr("operator") : reason);
}

} // namespace

TeleopPanel::TeleopPanel(SuggestionLink &link, QWidget *parent) : QWidget(parent), m_link(link)
{
    setObjectName(QStringLiteral("teleopPanel"));
    auto *layout = new QVBoxLayout(this);
    auto *form = new QFormLayout;
    m_send = new QCheckBox(tr("Send suggestions over UDP"), this);
    m_send->setObjectName(QStringLiteral("udpEnabled"));
    m_send->setToolTip(tr("One JSON datagram per frame to the robot, and stop every 100 ms while stopped; "
                          "nothing listens on a port"));
    form->addRow(m_send);
    m_target = new QLineEdit(QStringLiteral("127.0.0.1:5600"), this);
    m_target->setObjectName(QStringLiteral("udpTarget"));
    m_target->setToolTip(tr("HOST:PORT of the receiver"));
    form->addRow(tr("To"), m_target);
    m_holdFrames = spin(this, "holdFrames", 0, kMaxHoldFrames, 1, tr(" frames"),
                        tr("A new direction must come this many frames in a row before the suggestion changes"));
    m_holdFrames->setSpecialValueText(tr("off"));
    form->addRow(tr("Hold"), m_holdFrames);
    m_holdMs = spin(this, "holdMs", 0, kMaxMilliseconds, 50, tr(" ms"),
                    tr("A new direction must last this long before the suggestion changes"));
    m_holdMs->setSpecialValueText(tr("off"));
    form->addRow(tr("Hold for"), m_holdMs);
    // Always on: there is no value that turns it off.
    m_staleMs = spin(this, "staleMs", int(kMinStaleMs), int(kMaxStaleMs), 50, tr(" ms"),
                     tr("With no fresh result for this long the suggestion becomes STOP, sent again every 100 ms "
                        "until a fresh result comes (%1 to %2 ms)")
                         .arg(kMinStaleMs)
                         .arg(kMaxStaleMs));
    m_staleMs->setValue(int(kDefaultStaleMs));
    form->addRow(tr("Watchdog"), m_staleMs);
    layout->addLayout(form);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("teleopStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    auto *view = new QPushButton(tr("Teleoperation view"), this);
    view->setObjectName(QStringLiteral("teleopViewButton"));
    view->setToolTip(tr("Full screen: the image, the suggestion, the nearest obstacle and STOP (%1 opens and leaves it; "
                        "Esc is STOP there too)")
                         .arg(OperatorKeys::text(OperatorKeys::teleopView())));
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
    m_age.setInterval(kAgeRefreshMs);
    connect(&m_age, &QTimer::timeout, this, &TeleopPanel::updateStatus);
    setOptions(m_link.options());
}

void TeleopPanel::setClock(TeleopClock clock)
{
    m_clock = std::move(clock);
    updateStatus();
}

void TeleopPanel::setOptions(const TeleopOptions &options)
{
    {
        const QSignalBlocker a(m_holdFrames), b(m_holdMs), c(m_staleMs);
        m_holdFrames->setValue(options.hold.holdFrames);
        m_holdMs->setValue(int(std::clamp<std::int64_t>(options.hold.holdMs, 0, kMaxMilliseconds)));
        m_staleMs->setValue(int(options.staleMs <= 0 ? kDefaultStaleMs : std::clamp(options.staleMs, kMinStaleMs, kMaxStaleMs)));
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
    const TeleopOptions options{StabilizerOptions{m_holdFrames->value(), m_holdMs->value()}, m_staleMs->value()};
    if (auto applied = m_link.setOptions(options); !applied)
        m_error = QString::fromStdString(applied.error()); // the controls' ranges keep this from happening
    updateStatus();
}

QString TeleopPanel::robotToldText() const
{
    const std::optional<SentDatagram> &sent = m_link.state().lastSent;
    if (!m_link.isStreaming())
        return tr("Not sending");
    if (!sent)
        return tr("Robot told: nothing yet");
    const double ago = double(std::max<std::int64_t>(0, m_clock.monotonicMs() - sent->sentMonotonicMs)) / 1000.0;
    return tr("Robot told: %1 \u00b7 datagram %2 \u00b7 %3 s ago")
        .arg(toldWords(*sent))
        .arg(sent->datagram)
        .arg(ago, 0, 'f', ago < 10.0 ? 2 : 0);
}

void TeleopPanel::updateStatus()
{
    QString text;
    if (!m_error.isEmpty())
        text = tr("Not sending: %1").arg(m_error);
    else if (m_link.isStreaming())
        text = tr("Sending to %1\n%2").arg(QString::fromStdString(m_link.target()), robotToldText());
    else
        text = robotToldText();
    const TeleopState &state = m_link.state();
    if (state.operatorStop)
        text += tr("\nSTOP: operator STOP (%1 or the STOP button releases it)").arg(OperatorKeys::text(OperatorKeys::release()));
    else if (state.stopped)
        text += tr("\nSTOP: %1").arg(state.reason);
    if (m_status->text() != text)
        m_status->setText(text);
    if (const std::optional<SentDatagram> &sent = state.lastSent; sent && m_link.isStreaming())
        m_status->setToolTip(tr("Datagram %1 was about frame %2, sent at %3")
                                 .arg(sent->datagram)
                                 .arg(sent->sequence)
                                 .arg(QDateTime::fromMSecsSinceEpoch(sent->sentUnixMs).toString(QStringLiteral("HH:mm:ss.zzz"))));
    else
        m_status->setToolTip(QString());
    // Called at every frame: the style sheet only when it changes, as setting one restyles.
    const QString style = m_error.isEmpty() ? QString() : QStringLiteral("color: #c82828;");
    if (m_status->styleSheet() != style)
        m_status->setStyleSheet(style);
    // While streaming, "… s ago" goes on growing even when nothing is sent: that is the point of it.
    if (m_link.isStreaming() != m_age.isActive()) {
        if (m_link.isStreaming())
            m_age.start();
        else
            m_age.stop();
    }
}

} // namespace stereoavoid
