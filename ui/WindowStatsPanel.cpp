#include "ui/WindowStatsPanel.h"

#include "ui/FractionBar.h"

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
    const QStringList rows{tr("Mean"), tr("> T"), tr("Fraction"), tr("Valid")};
    for (int r = 0; r < rows.size(); ++r)
        grid->addWidget(new QLabel(rows[r], this), r + 1, 0);
    for (int k = 0; k < kWindowCount; ++k) {
        auto *title = new QLabel(QStringLiteral("<b>%1</b>").arg(QLatin1String(windowName(k).data())), this);
        title->setAlignment(Qt::AlignCenter);
        grid->addWidget(title, 0, k + 1);
        Column &c = m_columns[static_cast<std::size_t>(k)];
        c.mean = new QLabel(QStringLiteral("-"), this);
        c.above = new QLabel(QStringLiteral("-"), this);
        c.fraction = new FractionBar(this);
        c.valid = new QLabel(QStringLiteral("-"), this);
        const QString key = QLatin1String(windowName(k).data());
        c.mean->setObjectName(key + QStringLiteral("Mean"));
        c.above->setObjectName(key + QStringLiteral("Above"));
        c.fraction->setObjectName(key + QStringLiteral("Fraction"));
        c.valid->setObjectName(key + QStringLiteral("Valid"));
        for (QLabel *label : {c.mean, c.above, c.valid})
            label->setAlignment(Qt::AlignCenter);
        grid->addWidget(c.mean, 1, k + 1);
        grid->addWidget(c.above, 2, k + 1);
        grid->addWidget(c.fraction, 3, k + 1);
        grid->addWidget(c.valid, 4, k + 1);
        grid->setColumnStretch(k + 1, 1);
    }
}

void WindowStatsPanel::setReport(const FrameReport &report)
{
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowStats &w = report.decision.stats.windows[static_cast<std::size_t>(k)];
        const WindowSummary &s = report.decision.summaries[static_cast<std::size_t>(k)];
        Column &c = m_columns[static_cast<std::size_t>(k)];
        QString mean = std::isfinite(s.mean) ? QStringLiteral("%1 px").arg(s.mean, 0, 'f', 1) : tr("unknown");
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
    }
}

} // namespace stereoavoid
