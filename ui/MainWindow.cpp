#include "ui/MainWindow.h"

#include "core/Decision.h"
#include "core/FrameReport.h"
#include "core/ParameterTable.h"
#include "ui/DirectionStyle.h"
#include "ui/DisparityColorizer.h"
#include "ui/DisparityView.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QStatusBar>
#include <QVBoxLayout>

#include <opencv2/core.hpp>

#include <cstring>

namespace stereoavoid {

namespace {

QString qs(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

QComboBox *choiceBox(std::string_view key, QWidget *parent)
{
    auto *box = new QComboBox(parent);
    const ParameterSpec *spec = findParameter(key);
    for (std::string_view choice : spec->choices)
        box->addItem(qs(choice));
    box->setToolTip(qs(spec->help));
    return box;
}

QDoubleSpinBox *numberBox(std::string_view key, int decimals, double step, QWidget *parent)
{
    auto *box = new QDoubleSpinBox(parent);
    const ParameterSpec *spec = findParameter(key);
    box->setRange(spec->minimum, spec->maximum);
    box->setDecimals(decimals);
    box->setSingleStep(step);
    if (!spec->unit.empty())
        box->setSuffix(QStringLiteral(" ") + qs(spec->unit));
    box->setToolTip(qs(spec->help));
    return box;
}

} // namespace

MainWindow::MainWindow(const Settings &settings, QWidget *parent)
    : QMainWindow(parent)
    , m_settings(settings)
{
    setWindowTitle(QStringLiteral("StereoAvoid"));
    m_view = new DisparityView(this);
    setCentralWidget(m_view);
    buildPanel();
    setDecisionParameters(settings.decision);
    resize(1100, 640);
}

void MainWindow::buildPanel()
{
    auto *panel = new QWidget(this);
    auto *layout = new QVBoxLayout(panel);

    m_suggestion = new QLabel(panel);
    m_suggestion->setAlignment(Qt::AlignCenter);
    m_suggestion->setMinimumHeight(120);
    m_suggestion->setObjectName(QStringLiteral("suggestion"));
    layout->addWidget(m_suggestion);

    auto *methods = new QGroupBox(QStringLiteral("All methods"), panel);
    auto *methodsLayout = new QFormLayout(methods);
    const std::array<QString, 3> names{QStringLiteral("mean"), QStringLiteral("threshold"), QStringLiteral("multi")};
    for (std::size_t i = 0; i < names.size(); ++i) {
        m_methodOutcomes[i] = new QLabel(methods);
        methodsLayout->addRow(names[i], m_methodOutcomes[i]);
    }
    layout->addWidget(methods);

    auto *tuning = new QGroupBox(QStringLiteral("Decision"), panel);
    auto *form = new QFormLayout(tuning);
    m_method = choiceBox("method", tuning);
    m_threshold = numberBox("threshold", 1, 1.0, tuning);
    m_rate = numberBox("rate", 3, 0.01, tuning);
    m_invalid = choiceBox("invalid", tuning);
    form->addRow(qs(findParameter("method")->label), m_method);
    form->addRow(qs(findParameter("threshold")->label), m_threshold);
    form->addRow(qs(findParameter("rate")->label), m_rate);
    form->addRow(qs(findParameter("invalid")->label), m_invalid);
    layout->addWidget(tuning);
    layout->addStretch(1);

    const auto changed = [this] {
        DecisionParameters p = m_settings.decision;
        p.method = *decisionMethodFromString(m_method->currentText().toStdString());
        p.threshold = m_threshold->value();
        p.rate = m_rate->value();
        p.invalid = *invalidPolicyFromString(m_invalid->currentText().toStdString());
        if (!(p == m_settings.decision)) {
            m_settings.decision = p;
            reevaluate();
        }
    };
    connect(m_method, &QComboBox::currentIndexChanged, this, changed);
    connect(m_invalid, &QComboBox::currentIndexChanged, this, changed);
    connect(m_threshold, &QDoubleSpinBox::valueChanged, this, changed);
    connect(m_rate, &QDoubleSpinBox::valueChanged, this, changed);

    auto *dock = new QDockWidget(QStringLiteral("Decision"), this);
    dock->setObjectName(QStringLiteral("decisionDock"));
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
    dock->setWidget(panel);
    addDockWidget(Qt::RightDockWidgetArea, dock);
}

void MainWindow::setDecisionParameters(const DecisionParameters &parameters)
{
    m_settings.decision = parameters;
    const QSignalBlocker b1(m_method), b2(m_threshold), b3(m_rate), b4(m_invalid);
    m_method->setCurrentText(qs(toString(parameters.method)));
    m_threshold->setValue(parameters.threshold);
    m_rate->setValue(parameters.rate);
    m_invalid->setCurrentText(qs(toString(parameters.invalid)));
    reevaluate();
}

void MainWindow::setDisparity(const DisparityMap &map, const std::string &source)
{
    m_map = map;
    m_source = source;
    statusBar()->showMessage(QStringLiteral("%1 (%2x%3)").arg(qs(source)).arg(map.width()).arg(map.height()));
    reevaluate();
}

void MainWindow::showError(const QString &message)
{
    statusBar()->showMessage(message);
    m_suggestion->setText(QStringLiteral("<span style='font-size:20pt'>no data</span><br>%1").arg(message.toHtmlEscaped()));
}

void MainWindow::reevaluate()
{
    if (m_map.empty())
        return;
    FrameReport report;
    report.source = m_source;
    report.parameters = m_settings.decisionParameters();
    report.decision = evaluate(m_map, report.parameters);

    const DisparityColorizer colorizer(m_settings.matcher.range.minDisparity, m_settings.matcher.range.maxDisparity());
    cv::Mat1b above;
    cv::compare(m_map.pixels, report.parameters.threshold, above, cv::CMP_GT);
    QImage mask(above.cols, above.rows, QImage::Format_Alpha8);
    for (int y = 0; y < above.rows; ++y)
        std::memcpy(mask.scanLine(y), above.ptr(y), static_cast<std::size_t>(above.cols));
    m_view->setFrame(colorizer.colorize(m_map), report);
    m_view->setAboveMask(mask);

    const Direction d = report.decision.suggestion;
    m_suggestion->setText(QStringLiteral("<div style='font-size:56pt; color:%1'>%2</div>"
                                         "<div style='font-size:18pt; color:%1'><b>%3</b></div>")
                              .arg(directionColor(d).name(), directionSymbol(d), directionLabel(d)));
    const Decisions &all = report.decision.decisions;
    const std::array<Direction, 3> outcomes{all.mean, all.threshold, all.multi};
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        const bool selected = static_cast<int>(i) == static_cast<int>(report.parameters.method);
        m_methodOutcomes[i]->setText(QStringLiteral("<span style='color:%1'>%2 %3</span>%4")
                                         .arg(directionColor(outcomes[i]).name(), directionSymbol(outcomes[i]),
                                              directionLabel(outcomes[i]),
                                              selected ? QStringLiteral(" &nbsp;<b>(selected)</b>") : QString()));
    }
}

} // namespace stereoavoid
