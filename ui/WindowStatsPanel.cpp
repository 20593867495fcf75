#include "ui/WindowStatsPanel.h"

#include "ui/FractionBar.h"
#include "ui/WindowStyle.h"

#include <QGridLayout>
#include <QLabel>

#include <cmath>

namespace stereoavoid {

WindowStatsPanel::WindowStatsPanel(QWidget *parent)
    : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed); // the numbers are never squeezed
    auto *grid = new QGridLayout(this);
    grid->setContentsMargins(4, 4, 4, 4);
    const QStringList rows{tr("Mean"), tr("> T"), tr("Fraction"), tr("Valid"), tr("Floor")};
    for (int r = 0; r < rows.size(); ++r)
        grid->addWidget(new QLabel(rows[r], this), r + 1, 0);
    for (int k = 0; k < kWindowCount; ++k) {
        Column &c = m_columns[static_cast<std::size_t>(k)];
        c.title = new QLabel(this);
        c.title->setAlignment(Qt::AlignCenter);
        grid->addWidget(c.title, 0, k + 1);
        c.mean = new QLabel(QStringLiteral("-"), this);
        c.above = new QLabel(QStringLiteral("-"), this);
        c.fraction = new FractionBar(this);
        c.valid = new QLabel(QStringLiteral("-"), this);
        c.floor = new QLabel(QStringLiteral("-"), this);
        const QString key = QLatin1String(windowName(k).data());
        c.title->setObjectName(key + QStringLiteral("Title"));
        c.mean->setObjectName(key + QStringLiteral("Mean"));
        c.above->setObjectName(key + QStringLiteral("Above"));
        c.fraction->setObjectName(key + QStringLiteral("Fraction"));
        c.valid->setObjectName(key + QStringLiteral("Valid"));
        c.floor->setObjectName(key + QStringLiteral("Floor"));
        for (QLabel *label : {c.mean, c.above, c.valid, c.floor})
            label->setAlignment(Qt::AlignCenter);
        // Room for two lines from the start (a distance under the mean, the blind share under
        // the valid one): the panel's height never jumps, and a window grabbed before its layout
        // has caught up (the screenshot mode) shows them whole.
        for (QLabel *label : {c.mean, c.valid})
            label->setMinimumHeight(2 * label->fontMetrics().lineSpacing());
        grid->addWidget(c.mean, 1, k + 1);
        grid->addWidget(c.above, 2, k + 1);
        grid->addWidget(c.fraction, 3, k + 1);
        grid->addWidget(c.valid, 4, k + 1);
        grid->addWidget(c.floor, 5, k + 1);
        grid->setColumnStretch(k + 1, 1);
        setTitle(k, std::nullopt, 0.0);
    }
    m_ground = new QLabel(tr("Ground: off"), this);
    m_ground->setObjectName(QStringLiteral("groundLine"));
    grid->addWidget(m_ground, 6, 0, 1, kWindowCount + 1);
}

QString WindowStatsPanel::groundText(const GroundOutcome &ground)
{
    // Short enough for the panel's narrowest width; the reason of "unavailable" is in the tooltip.
    const QString mode = QLatin1String(toString(ground.mode).data());
    if (ground.mode == GroundMode::Off)
        return tr("Ground: off");
    if (!ground.unavailable.empty() || !ground.mount)
        return tr("Ground %1: unavailable").arg(mode);
    const QString mount = tr("%1 m, %2° down").arg(ground.mount->heightM, 0, 'f', 2).arg(ground.mount->pitchDeg, 0, 'f', 1);
    if (ground.mode == GroundMode::Model)
        return tr("Ground model: %1").arg(mount);
    return ground.fitted ? tr("Ground fitted: %1").arg(mount) : tr("Fit failed: %1 given").arg(mount);
}

void WindowStatsPanel::setTitle(int window, std::optional<WindowSummary> summary, double minKnown)
{
    Column &column = m_columns[static_cast<std::size_t>(window)];
    QLabel *title = column.title;
    // The unknown look of the views: a grey title over a greyed column. Set on a change only: a
    // style sheet is parsed again at every call.
    const bool unknown = summary && summary->unknown;
    if (column.unknown != unknown) {
        column.unknown = unknown;
        title->setStyleSheet(unknown ? QStringLiteral("QLabel { background: %1; color: black; border-radius: 3px; }")
                                           .arg(unknownWindowColor().name())
                                     : QString());
    }
    // Two lines always, the name and the known share, so that the panel keeps its height when a
    // window turns unknown; small, so that "unknown 24 %" is no wider than "100 % blind" below it.
    const QString name = QLatin1String(windowName(window).data());
    if (!summary) {
        title->setText(QStringLiteral("<b>%1</b><br><small>-</small>").arg(name));
        return;
    }
    const QString share = knownShareText(summary->known);
    const QString minimum = QString::number(100.0 * minKnown, 'g', 3) + QStringLiteral(" %");
    if (unknown) {
        title->setText(QStringLiteral("<b>%1</b><br><small>%2</small>").arg(name, tr("unknown %1").arg(share)));
        title->setToolTip(tr("<p>Known share q %1, below min-known %2: the matcher saw too little of this window. "
                             "It is never chosen, and when all three are unknown every method says stop.</p>")
                              .arg(share, minimum));
    } else {
        title->setText(QStringLiteral("<b>%1</b><br><small>%2</small>").arg(name, tr("known %1").arg(share)));
        title->setToolTip(tr("<p>Known share q %1 (min-known %2): the part of the window the matcher matched, "
                             "floor pixels left out.</p>")
                              .arg(share, minimum));
    }
}

void WindowStatsPanel::setReport(const FrameReport &report)
{
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = report.decision.stats.windows[static_cast<std::size_t>(k)];
        const WindowSummary &s = report.decision.summaries[static_cast<std::size_t>(k)];
        Column &c = m_columns[static_cast<std::size_t>(k)];
        // An infinite mean (policy exclude, nothing valid) is not "unknown" in the sense of SPEC 4a.
        QString mean = std::isfinite(s.mean) ? QStringLiteral("%1 px").arg(s.mean, 0, 'f', 1) : tr("none valid");
        if (report.calibration && std::isfinite(s.mean) && s.mean > 0)
            mean += QStringLiteral("\n%1 m").arg(report.calibration->depthOf(s.mean), 0, 'f', 2);
        c.mean->setText(mean);
        c.above->setText(QString::number(w.above));
        c.fraction->setValues(s.fraction, report.parameters.rate);
        const double pixels = std::max<double>(1.0, double(w.pixels));
        QString valid = QStringLiteral("%1 %").arg(100.0 * double(w.valid) / pixels, 0, 'f', 0);
        if (w.blind > 0)
            valid += tr("\n%1 % blind").arg(100.0 * double(w.blind) / pixels, 0, 'f', 0);
        c.valid->setText(valid);
        c.floor->setText(QStringLiteral("%1 %").arg(100.0 * double(w.floor) / pixels, 0, 'f', 0));
        setTitle(k, s, report.parameters.minKnown);
        // Greyed, not hidden: the numbers still tell why, but no decision method reads them.
        for (QWidget *cell : std::initializer_list<QWidget *>{c.mean, c.above, c.fraction, c.valid, c.floor})
            cell->setEnabled(!s.unknown);
    }
    const GroundOutcome &ground = report.decision.ground;
    m_ground->setText(groundText(ground));
    m_ground->setToolTip(!ground.unavailable.empty() ? QString::fromStdString(ground.unavailable)
                         : ground.mode == GroundMode::Off
                             ? tr("Every pixel counts, floor included (the paper's behaviour).")
                             : tr("Floor pixels count as disparity 0, never above T, and leave the known share."));
}

} // namespace stereoavoid
