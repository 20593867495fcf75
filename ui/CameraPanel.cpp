#include "ui/CameraPanel.h"

#include "core/base/QtText.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace stereoavoid {

namespace {

// A range in absolute units, or wider than kMaxWholeSteps, is mapped onto this many slider steps.
constexpr int kSliderSteps = 1000;
constexpr double kMaxWholeSteps = 1 << 20;

QString label(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return CameraPanel::tr("Exposure");
    case CameraFeature::Gain: return CameraPanel::tr("Gain");
    case CameraFeature::Shutter: return CameraPanel::tr("Shutter");
    case CameraFeature::WhiteBalance: return CameraPanel::tr("White balance (U, V)");
    }
    return {};
}

bool isWhole(double v) { return std::floor(v) == v; }

} // namespace

CameraPanel::CameraPanel(QWidget *parent)
    : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("cameraStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    auto *grid = new QGridLayout;
    layout->addLayout(grid);
    layout->addStretch(1);
    for (std::size_t i = 0; i < m_rows.size(); ++i) {
        m_rows[i].feature = kCameraFeatures[i];
        buildRow(m_rows[i], static_cast<int>(2 * i), grid);
    }
    setControls(nullptr, QString());
}

void CameraPanel::buildRow(Row &row, int gridRow, QGridLayout *grid)
{
    const QString key = QStringLiteral("camera-") + qs(toString(row.feature));
    grid->addWidget(new QLabel(label(row.feature), this), gridRow, 0);
    row.automatic = new QCheckBox(tr("auto"), this);
    row.automatic->setObjectName(key + QStringLiteral("-auto"));
    grid->addWidget(row.automatic, gridRow, 1);
    row.slider = new QSlider(Qt::Horizontal, this);
    row.slider->setObjectName(key + QStringLiteral("-slider"));
    grid->addWidget(row.slider, gridRow, 2);
    row.value = new QDoubleSpinBox(this);
    row.value->setObjectName(key + QStringLiteral("-value"));
    row.value->setKeyboardTracking(false); // applied when typing ends, not per keystroke
    grid->addWidget(row.value, gridRow, 3);
    if (row.feature == CameraFeature::WhiteBalance) {
        row.value2 = new QDoubleSpinBox(this);
        row.value2->setObjectName(key + QStringLiteral("-value2"));
        row.value2->setKeyboardTracking(false);
        grid->addWidget(row.value2, gridRow, 4);
    }
    row.reason = new QLabel(this);
    row.reason->setObjectName(key + QStringLiteral("-reason"));
    row.reason->setWordWrap(true);
    grid->addWidget(row.reason, gridRow + 1, 1, 1, 4);

    const std::size_t index = static_cast<std::size_t>(&row - m_rows.data());
    connect(row.automatic, &QCheckBox::toggled, this, [this, index] { apply(m_rows[index]); });
    connect(row.value, &QDoubleSpinBox::valueChanged, this, [this, index] { apply(m_rows[index]); });
    if (row.value2)
        connect(row.value2, &QDoubleSpinBox::valueChanged, this, [this, index] { apply(m_rows[index]); });
    connect(row.slider, &QSlider::valueChanged, this, [this, index](int position) { sliderMoved(m_rows[index], position); });
}

void CameraPanel::setControls(CameraControls *controls, const QString &sourceDescription)
{
    m_controls = controls;
    m_description = sourceDescription;
    m_settings = {};
    refresh();
}

void CameraPanel::refresh()
{
    if (!m_controls) {
        const QString why = m_description.isEmpty()
            ? tr("No source: no camera controls.")
            : tr("%1 has no camera controls (only dc1394 and v4l2 cameras have).").arg(m_description);
        m_status->setText(why);
        for (Row &row : m_rows)
            disableRow(row, tr("no camera controls"));
        return;
    }
    m_status->setText(m_description);
    const std::vector<CameraFeatureState> states = m_controls->cameraFeatures();
    for (Row &row : m_rows) {
        const auto state = std::find_if(states.begin(), states.end(),
                                        [&](const CameraFeatureState &s) { return s.feature == row.feature; });
        if (state == states.end())
            disableRow(row, tr("the camera does not report its %1").arg(qs(toString(row.feature))));
        else
            showRow(row, *state);
    }
}

QString CameraPanel::statusText() const
{
    return m_status->text();
}

void CameraPanel::disableRow(Row &row, const QString &reason)
{
    row.state = {};
    row.state.feature = row.feature;
    for (QWidget *w : {static_cast<QWidget *>(row.automatic), static_cast<QWidget *>(row.slider),
                       static_cast<QWidget *>(row.value), static_cast<QWidget *>(row.value2)}) {
        if (w)
            w->setEnabled(false);
    }
    row.reason->setText(reason);
    row.reason->setVisible(true);
}

void CameraPanel::showRow(Row &row, const CameraFeatureState &state)
{
    if (!state.available) {
        disableRow(row, state.unavailableReason.empty() ? tr("this camera has no %1 control").arg(qs(toString(row.feature)))
                                                        : qs(state.unavailableReason));
        return;
    }
    row.state = state;
    // Raw register units are whole numbers, stepped one by one; absolute units ("dB", "s") are not.
    row.integral = state.unit.empty() && isWhole(state.minimum) && isWhole(state.maximum)
        && state.maximum - state.minimum <= kMaxWholeSteps;
    const QSignalBlocker blockAuto(row.automatic), blockSlider(row.slider), blockValue(row.value);
    const std::optional<QSignalBlocker> blockValue2 = row.value2 ? std::optional<QSignalBlocker>(row.value2) : std::nullopt;
    const bool automatic = state.hasAuto && (state.current.automatic || !state.hasManual);
    row.automatic->setChecked(automatic);
    row.automatic->setEnabled(state.hasAuto && state.hasManual);
    const bool manual = state.hasManual && !automatic;
    for (QDoubleSpinBox *spin : {row.value, row.value2}) {
        if (!spin)
            continue;
        spin->setDecimals(row.integral ? 0 : 4);
        spin->setRange(state.minimum, state.maximum);
        spin->setSingleStep(row.integral ? 1.0 : (state.maximum - state.minimum) / 100.0);
        spin->setSuffix(state.unit.empty() ? QString() : QStringLiteral(" ") + qs(state.unit));
        spin->setEnabled(manual);
    }
    row.value->setValue(state.current.value);
    if (row.value2)
        row.value2->setValue(state.current.value2);
    row.slider->setRange(row.integral ? static_cast<int>(state.minimum) : 0,
                         row.integral ? static_cast<int>(state.maximum) : kSliderSteps);
    row.slider->setValue(sliderPosition(row, state.current.value));
    row.slider->setEnabled(manual);
    QString reason;
    if (!state.hasManual)
        reason = tr("automatic only on this camera");
    else if (!state.hasAuto)
        reason = tr("no automatic mode on this camera");
    row.reason->setText(reason);
    row.reason->setVisible(!reason.isEmpty());
}

int CameraPanel::sliderPosition(const Row &row, double value) const
{
    if (row.integral)
        return static_cast<int>(std::lround(value));
    const double span = row.state.maximum - row.state.minimum;
    return span > 0.0 ? static_cast<int>(std::lround((value - row.state.minimum) / span * kSliderSteps)) : 0;
}

void CameraPanel::sliderMoved(Row &row, int position)
{
    const double value = row.integral
        ? position
        : row.state.minimum + (row.state.maximum - row.state.minimum) * position / kSliderSteps;
    row.value->setValue(value); // applies through the spin box
}

void CameraPanel::apply(Row &row)
{
    if (!m_controls || !row.state.available)
        return;
    CameraFeatureValue value;
    value.automatic = row.automatic->isChecked();
    value.value = row.value->value();
    value.value2 = row.value2 ? row.value2->value() : 0.0;
    if (auto set = m_controls->setCameraFeature(row.feature, value); !set) {
        const QString message = qs(set.error());
        m_status->setText(message);
        emit errorOccurred(message);
        refresh(); // the camera's values again, with the refusal kept in view
        m_status->setText(message);
        return;
    }
    m_settings[row.feature] = value;
    m_status->setText(tr("%1: %2 set to %3")
                          .arg(m_description, qs(toString(row.feature)),
                               QString::fromStdString(formatCameraFeatureValue(row.feature, value))));
    {
        // The camera's own view of what it took (it may round to its steps).
        const QSignalBlocker block(row.slider);
        row.slider->setValue(sliderPosition(row, value.value));
    }
    const bool manual = !value.automatic && row.state.hasManual;
    for (QWidget *w : {static_cast<QWidget *>(row.slider), static_cast<QWidget *>(row.value),
                       static_cast<QWidget *>(row.value2)}) {
        if (w)
            w->setEnabled(manual);
    }
    emit cameraFeatureChanged(row.feature, value);
}

void CameraPanel::apply(const CameraSettings &settings)
{
    if (!m_controls || settings.empty())
        return;
    if (auto applied = applyCameraSettings(*m_controls, settings); !applied)
        emit errorOccurred(QString::fromStdString(applied.error()));
    refresh();
}

} // namespace stereoavoid
