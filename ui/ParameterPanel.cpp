#include "ui/ParameterPanel.h"

#include "core/base/QtText.h"
#include "core/settings/ProfileFile.h"
#include "core/settings/SettingsCheck.h"
#include "core/stereo/Rectifier.h"

#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <limits>
#include <cmath>

namespace stereoavoid {

namespace {

QString labelOf(const ParameterSpec &spec)
{
    return spec.unit.empty() ? qs(spec.label) : qs(spec.label) + QStringLiteral(" (") + qs(spec.unit) + ')';
}

// Rich text, so that Qt wraps the longer help lines instead of drawing one screen-wide tip.
QString toolTipOf(const ParameterSpec &spec)
{
    return QStringLiteral("<p>%1</p><p>Allowed: %2</p>")
        .arg(qs(spec.help).toHtmlEscaped(), QString::fromStdString(spec.allowed()).toHtmlEscaped());
}

QString groupTitle(std::string_view group)
{
    if (group == "stereo")
        return QStringLiteral("Stereo matching");
    QString title = qs(group);
    if (!title.isEmpty())
        title[0] = title[0].toUpper();
    return title;
}

// Real rows: fine enough for r (0..1) and for T in pixels, without noise digits.
int decimalsOf(const ParameterSpec &spec) { return spec.maximum - spec.minimum <= 1.0 ? 3 : 2; }

double stepOf(const ParameterSpec &spec)
{
    const double span = spec.maximum - spec.minimum;
    return span <= 1.0 ? 0.01 : span <= 10.0 ? 0.1 : 1.0;
}

// The band's TOP stays this far below BOTTOM (one unit of the spin boxes' last digit).
constexpr double kBandGap = 0.001;
constexpr int kBandDecimals = 3;

// Distances offered for T; beyond them a disparity is under a pixel or the camera's near limit.
constexpr double kMinMetres = 0.01;
constexpr double kMaxMetres = 100.0;

class FileProfileDialogs : public ProfileDialogs
{
public:
    QString askSavePath(QWidget *parent, const QString &suggested) override
    {
        QDir().mkpath(QFileInfo(suggested).absolutePath());
        return QFileDialog::getSaveFileName(parent, QObject::tr("Save profile"), suggested, filter());
    }

    QString askOpenPath(QWidget *parent) override
    {
        return QFileDialog::getOpenFileName(parent, QObject::tr("Load profile"), ProfileLibrary::defaultFolder(),
                                            filter());
    }

private:
    static QString filter() { return QObject::tr("StereoAvoid profiles (*.json);;All files (*)"); }
};

// Scrolls vertically only and is never narrower than its rows, which are wider once polished
// and once the distance box shows; a fixed minimum width would be stale in both cases.
class VerticalScrollArea : public QScrollArea
{
public:
    using QScrollArea::QScrollArea;

    QSize minimumSizeHint() const override
    {
        const QSize base = QScrollArea::minimumSizeHint();
        if (!widget())
            return base;
        const int scrollBar = style()->pixelMetric(QStyle::PM_ScrollBarExtent, nullptr, this);
        return {std::max(base.width(), widget()->minimumSizeHint().width() + scrollBar + 2 * frameWidth()),
                base.height()};
    }

    bool eventFilter(QObject *watched, QEvent *event) override
    {
        if (watched == widget() && event->type() == QEvent::LayoutRequest)
            updateGeometry();
        return QScrollArea::eventFilter(watched, event);
    }
};

// Integer rows hold offset + k * period; k is the slider position.
int gridIndex(int offset, int period, int kMin, int kMax, double value)
{
    const double k = std::round((value - offset) / period);
    return static_cast<int>(std::clamp(k, double(kMin), double(kMax)));
}

} // namespace

ProfileDialogs::~ProfileDialogs() = default;

ParameterPanel::ParameterPanel(QWidget *parent)
    : QWidget(parent)
    , m_dialogs(std::make_shared<FileProfileDialogs>())
{
    auto *content = new QWidget;
    content->setObjectName(QStringLiteral("parameterRows"));
    auto *contentLayout = new QVBoxLayout(content);
    contentLayout->setContentsMargins(4, 4, 4, 4);

    // Every group in table order; "input" only describes map files and has no place here.
    std::vector<std::string_view> groups;
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.group != "input" && std::find(groups.begin(), groups.end(), spec.group) == groups.end())
            groups.push_back(spec.group);
    }
    m_rows.reserve(parameterTable().size());
    for (std::string_view group : groups)
        contentLayout->addWidget(buildGroup(group, content));
    contentLayout->addStretch(1);

    // The rows scroll; the profile buttons and the message stay in view on a small screen.
    m_scroll = new VerticalScrollArea(this);
    m_scroll->setObjectName(QStringLiteral("parameterScroll"));
    m_scroll->setWidgetResizable(true);
    m_scroll->setFrameShape(QFrame::NoFrame);
    m_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_scroll->setWidget(content);

    auto *profiles = new QGroupBox(tr("Profiles"), this);
    profiles->setObjectName(QStringLiteral("group-profiles"));
    auto *profileLayout = new QHBoxLayout(profiles);
    auto *reset = new QPushButton(tr("Reset to defaults"), profiles);
    reset->setObjectName(QStringLiteral("reset-defaults"));
    auto *save = new QPushButton(tr("Save…"), profiles);
    save->setObjectName(QStringLiteral("save-profile"));
    auto *load = new QPushButton(tr("Load…"), profiles);
    load->setObjectName(QStringLiteral("load-profile"));
    profileLayout->addWidget(reset);
    profileLayout->addWidget(save);
    profileLayout->addWidget(load);
    connect(reset, &QPushButton::clicked, this, &ParameterPanel::resetToDefaults);
    connect(save, &QPushButton::clicked, this, &ParameterPanel::saveProfileAs);
    connect(load, &QPushButton::clicked, this, &ParameterPanel::loadProfileFrom);

    m_message = new QLabel(this);
    m_message->setObjectName(QStringLiteral("message"));
    m_message->setWordWrap(true);
    m_message->setTextFormat(Qt::PlainText); // messages quote ranges such as "0 <= TOP < BOTTOM"
    m_message->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_message->hide();

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_scroll, 1);
    layout->addWidget(profiles);
    layout->addWidget(m_message);

    for (const Row &row : m_rows)
        connectRow(row);
    alignNumberBoxes();
    if (m_thresholdMetres)
        connect(m_thresholdMetres, &QDoubleSpinBox::valueChanged, this, &ParameterPanel::editThresholdMetres);

    m_accepted = m_shown;
    showValues();
}

// One width for every number box, so that sliders and values line up in columns. (Labels keep
// their group's width: the threshold row, with its distance box, would otherwise widen the panel.)
void ParameterPanel::alignNumberBoxes()
{
    std::vector<QAbstractSpinBox *> boxes;
    for (const Row &row : m_rows) {
        if (row.integer)
            boxes.push_back(row.integer);
        if (row.real)
            boxes.push_back(row.real);
    }
    if (m_thresholdMetres)
        boxes.push_back(m_thresholdMetres);
    int width = 0;
    for (QAbstractSpinBox *box : boxes)
        width = std::max(width, box->sizeHint().width());
    for (QAbstractSpinBox *box : boxes)
        box->setFixedWidth(width);
}


ParameterPanel::~ParameterPanel() = default;

QWidget *ParameterPanel::buildGroup(std::string_view group, QWidget *parent)
{
    auto *box = new QGroupBox(groupTitle(group), parent);
    box->setObjectName(QStringLiteral("group-") + qs(group));
    auto *form = new QFormLayout(box);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.group != group)
            continue;
        Row row;
        row.spec = &spec;
        QWidget *editor = buildEditor(row, box);
        auto *label = new QLabel(labelOf(spec), box);
        label->setToolTip(toolTipOf(spec));
        label->setBuddy(editor->focusProxy() ? editor->focusProxy() : editor);
        form->addRow(label, editor);
        if (spec.key == "threshold" && m_thresholdMetres) {
            // On a row of its own: beside T's box it made the panel wider than every other row.
            auto *metresLabel = new QLabel(tr("T as distance"), box);
            metresLabel->setToolTip(m_thresholdMetres->toolTip());
            metresLabel->setBuddy(m_thresholdMetres);
            auto *metresLine = new QWidget(box);
            auto *metresLayout = new QHBoxLayout(metresLine);
            metresLayout->setContentsMargins(0, 0, 0, 0);
            metresLayout->addStretch(1);
            metresLayout->addWidget(m_thresholdMetres);
            form->addRow(metresLabel, metresLine);
            m_metresForm = form; // shown or hidden by showMetres, with the calibration
            m_metresLine = metresLine;
        }
        m_rows.push_back(row);
    }
    return box;
}

QWidget *ParameterPanel::buildEditor(Row &row, QWidget *parent)
{
    const ParameterSpec &spec = *row.spec;
    const QString key = qs(spec.key);
    const QString tip = toolTipOf(spec);
    const QString suffix = spec.unit.empty() ? QString() : QStringLiteral(" ") + qs(spec.unit);

    switch (spec.kind) {
    case ParameterKind::Choice: {
        auto *combo = new QComboBox(parent);
        combo->setObjectName(key);
        combo->setToolTip(tip);
        for (std::string_view choice : spec.choices)
            combo->addItem(qs(choice));
        guardWheel(combo);
        row.choice = combo;
        return combo;
    }
    case ParameterKind::Fractions: {
        auto *pair = new QWidget(parent);
        pair->setObjectName(key);
        pair->setToolTip(tip);
        auto *layout = new QHBoxLayout(pair);
        layout->setContentsMargins(0, 0, 0, 0);
        const auto fraction = [&](const QString &name) {
            auto *spin = new QDoubleSpinBox(pair);
            spin->setObjectName(key + '-' + name);
            spin->setToolTip(tip);
            spin->setDecimals(kBandDecimals);
            spin->setSingleStep(0.01);
            spin->setRange(spec.minimum, spec.maximum);
            spin->setKeyboardTracking(false);
            guardWheel(spin);
            return spin;
        };
        row.top = fraction(QStringLiteral("top"));
        row.bottom = fraction(QStringLiteral("bottom"));
        layout->addWidget(row.top, 1);
        layout->addWidget(new QLabel(tr("to"), pair));
        layout->addWidget(row.bottom, 1);
        pair->setFocusProxy(row.top);
        return pair;
    }
    case ParameterKind::Integer:
    case ParameterKind::Real:
        break;
    }

    auto *line = new QWidget(parent);
    auto *layout = new QHBoxLayout(line);
    layout->setContentsMargins(0, 0, 0, 0);
    row.slider = new QSlider(Qt::Horizontal, line);
    row.slider->setObjectName(key + QStringLiteral("-slider"));
    row.slider->setToolTip(tip);
    row.slider->setMinimumWidth(60);
    guardWheel(row.slider);
    layout->addWidget(row.slider, 1);

    QAbstractSpinBox *spinBox = nullptr;
    if (spec.kind == ParameterKind::Integer) {
        // The values a row allows are a grid: odd multiples of m are m (2k + 1), the others m k.
        const int m = std::max(spec.multipleOf, 1);
        row.offset = spec.odd ? m : 0;
        row.period = spec.odd ? 2 * m : m;
        const int kMin = static_cast<int>(std::ceil((spec.minimum - row.offset) / row.period));
        const int kMax = static_cast<int>(std::floor((spec.maximum - row.offset) / row.period));
        row.slider->setRange(kMin, kMax);
        row.integer = new QSpinBox(line);
        row.integer->setRange(row.offset + kMin * row.period, row.offset + kMax * row.period);
        row.integer->setSingleStep(row.period);
        row.integer->setSuffix(suffix);
        spinBox = row.integer;
    } else {
        const int decimals = decimalsOf(spec);
        row.sliderStep = stepOf(spec);
        row.slider->setRange(0, static_cast<int>(std::lround((spec.maximum - spec.minimum) / row.sliderStep)));
        row.real = new QDoubleSpinBox(line);
        row.real->setDecimals(decimals);
        const double lowest = spec.minimumExclusive ? spec.minimum + std::pow(10.0, -decimals) : spec.minimum;
        if (spec.optional) {
            // One step below the lowest value stands for "not given" (Qt's special value).
            row.unsetValue = spec.minimumExclusive ? spec.minimum : spec.minimum - row.sliderStep;
            row.real->setRange(row.unsetValue, spec.maximum);
            row.real->setSpecialValueText(tr("not given"));
        } else {
            row.real->setRange(lowest, spec.maximum);
        }
        row.real->setSingleStep(row.sliderStep);
        row.real->setSuffix(suffix);
        spinBox = row.real;
    }
    spinBox->setObjectName(key);
    spinBox->setToolTip(tip);
    // One edit is one change: no half-typed values reach the matcher.
    spinBox->setKeyboardTracking(false);
    spinBox->setAlignment(Qt::AlignRight);
    guardWheel(spinBox);
    layout->addWidget(spinBox);
    line->setFocusProxy(spinBox);

    if (spec.key == "threshold") {
        m_thresholdMetres = new QDoubleSpinBox(parent);
        m_thresholdMetres->setObjectName(QStringLiteral("threshold-metres"));
        m_thresholdMetres->setToolTip(
            tr("<p>The distance at which an obstacle has disparity T: Z = f B / T, from the calibration. "
               "Entering a distance sets T.</p>"));
        m_thresholdMetres->setPrefix(QStringLiteral("≈ "));
        m_thresholdMetres->setSuffix(QStringLiteral(" m"));
        m_thresholdMetres->setDecimals(2);
        m_thresholdMetres->setSingleStep(0.05);
        m_thresholdMetres->setRange(kMinMetres, kMaxMetres);
        m_thresholdMetres->setKeyboardTracking(false);
        m_thresholdMetres->setAlignment(Qt::AlignRight);
        guardWheel(m_thresholdMetres); // its own row, under T's (see buildGroup)
    }
    return line;
}

void ParameterPanel::connectRow(const Row &row)
{
    const ParameterSpec *spec = row.spec;
    if (row.choice) {
        connect(row.choice, &QComboBox::currentIndexChanged, this, [this, spec](int index) {
            if (index >= 0 && index < static_cast<int>(spec->choices.size()))
                edit(*spec, std::string(spec->choices[static_cast<std::size_t>(index)]));
        });
    } else if (row.top) {
        connect(row.top, &QDoubleSpinBox::valueChanged, this, [this, spec](double top) {
            Band band = std::get<Band>(spec->read(m_shown));
            band.top = top;
            if (band.top < band.bottom)
                edit(*spec, band);
        });
        connect(row.bottom, &QDoubleSpinBox::valueChanged, this, [this, spec](double bottom) {
            Band band = std::get<Band>(spec->read(m_shown));
            band.bottom = bottom;
            if (band.top < band.bottom)
                edit(*spec, band);
        });
    } else if (row.integer) {
        const int offset = row.offset;
        const int period = row.period;
        const int kMin = row.slider->minimum();
        const int kMax = row.slider->maximum();
        // A typed value off the grid (an even block size, 100 disparities) snaps to the nearest.
        connect(row.integer, &QSpinBox::valueChanged, this, [=, this](int value) {
            edit(*spec, double(offset + gridIndex(offset, period, kMin, kMax, value) * period));
        });
        connect(row.slider, &QSlider::valueChanged, this,
                [=, this](int k) { edit(*spec, double(offset + k * period)); });
    } else if (row.real) {
        QDoubleSpinBox *spin = row.real;
        const double step = row.sliderStep;
        const double unset = row.unsetValue;
        // An optional row's lowest position is "not given".
        const auto valueOf = [spec, unset](double value) {
            return spec->optional && value <= unset ? std::numeric_limits<double>::quiet_NaN() : value;
        };
        connect(spin, &QDoubleSpinBox::valueChanged, this, [this, spec, valueOf](double value) { edit(*spec, valueOf(value)); });
        connect(row.slider, &QSlider::valueChanged, this, [this, spec, spin, step, valueOf](int position) {
            edit(*spec, valueOf(std::clamp(spec->minimum + position * step, spin->minimum(), spin->maximum())));
        });
    }
}

// Turning the wheel over the panel scrolls it; it changes a value only in the editor that has
// focus, so that scrolling past a row never retunes the robot.
void ParameterPanel::guardWheel(QWidget *editor)
{
    editor->setFocusPolicy(Qt::StrongFocus);
    editor->installEventFilter(this);
}

bool ParameterPanel::eventFilter(QObject *watched, QEvent *event)
{
    if (event->type() == QEvent::Wheel) {
        auto *widget = qobject_cast<QWidget *>(watched);
        if (widget && !widget->hasFocus()) {
            if (m_scroll)
                QCoreApplication::sendEvent(m_scroll->verticalScrollBar(), event);
            return true;
        }
    }
    return QWidget::eventFilter(watched, event);
}

void ParameterPanel::edit(const ParameterSpec &spec, const ParameterValue &value)
{
    if (m_filling)
        return;
    const Settings before = m_shown;
    // The write may change other rows too (a matcher brings its own defaults, a downscale factor
    // rescales T and the search range): show them all.
    spec.write(m_shown, value);
    showValues();
    accept();
    if (spec.key == "downscale" && m_accepted.downscale != before.downscale && m_accepted.downscale == m_shown.downscale)
        showMessage(downscaleMessage(before, m_accepted), false);
}

QString ParameterPanel::downscaleMessage(const Settings &before, const Settings &after) const
{
    const auto resolution = [](int downscale) {
        return downscale == 1 ? tr("full size") : tr("1/%1").arg(downscale);
    };
    const auto pixels = [](double value) { return QString::number(value, 'g', 4); };
    QString message = tr("T %1 px at %2 is %3 px at %4")
                          .arg(pixels(before.decision.threshold), resolution(before.downscale),
                               pixels(after.decision.threshold), resolution(after.downscale));
    // Calibrated, the distance is what stays; without, the disparity scales with the image.
    if (m_calibration)
        message += tr(" (%1 m, kept)").arg(depthAtDownscale(*m_calibration, after.decision.threshold, after.downscale), 0, 'f', 2);
    else
        message += tr(" (a disparity scales with the image)");
    message += tr("; search range %1 px (was %2)")
                   .arg(after.matcher.range.numDisparities)
                   .arg(before.matcher.range.numDisparities);
    return message;
}

void ParameterPanel::editThresholdMetres(double metres)
{
    if (m_filling || !m_calibration)
        return;
    const ParameterSpec *spec = findParameter("threshold");
    const double disparity = disparityAtDownscale(*m_calibration, metres, m_shown.downscale);
    if (!spec || !std::isfinite(disparity))
        return;
    edit(*spec, std::clamp(disparity, spec->minimum, spec->maximum));
}

void ParameterPanel::showValues()
{
    const bool wasFilling = m_filling;
    m_filling = true;
    for (const Row &row : m_rows) {
        const ParameterValue value = row.spec->read(m_shown);
        if (row.choice) {
            const auto &choices = row.spec->choices;
            const auto it = std::find(choices.begin(), choices.end(), std::get<std::string>(value));
            row.choice->setCurrentIndex(it == choices.end() ? -1 : static_cast<int>(it - choices.begin()));
        } else if (row.top) {
            const Band band = std::get<Band>(value);
            // Open both ranges first, so that neither value is clamped by the old other end.
            row.top->setRange(row.spec->minimum, row.spec->maximum);
            row.bottom->setRange(row.spec->minimum, row.spec->maximum);
            row.top->setValue(band.top);
            row.bottom->setValue(band.bottom);
            row.top->setMaximum(band.bottom - kBandGap);
            row.bottom->setMinimum(band.top + kBandGap);
        } else if (row.integer) {
            const double v = std::get<double>(value);
            row.integer->setValue(static_cast<int>(std::lround(v)));
            row.slider->setValue(
                gridIndex(row.offset, row.period, row.slider->minimum(), row.slider->maximum(), v));
        } else if (row.real) {
            const double v = std::isnan(std::get<double>(value)) ? row.unsetValue : std::get<double>(value);
            row.real->setValue(v);
            row.slider->setValue(static_cast<int>(std::lround((v - row.spec->minimum) / row.sliderStep)));
        }
    }
    showMetres();
    m_filling = wasFilling;
}

void ParameterPanel::showMetres()
{
    if (!m_thresholdMetres)
        return;
    m_metresForm->setRowVisible(m_metresLine, m_calibration.has_value());
    m_thresholdMetres->setVisible(m_calibration.has_value());
    if (!m_calibration)
        return;
    const double depth = depthAtDownscale(*m_calibration, m_shown.decision.threshold, m_shown.downscale);
    m_thresholdMetres->setValue(std::isfinite(depth) ? depth : kMaxMetres);
}

void ParameterPanel::setSourceMount(std::optional<CameraMount> mount)
{
    m_sourceMount = mount;
    for (const Row &row : m_rows) {
        if (!row.real || !row.spec->optional)
            continue;
        QString text = tr("not given");
        if (mount && row.spec->key == "camera-height")
            text = tr("source's %1 m").arg(mount->heightM, 0, 'f', 2);
        else if (mount && row.spec->key == "camera-pitch")
            text = tr("source's %1°").arg(mount->pitchDeg, 0, 'f', 1);
        row.real->setSpecialValueText(text);
    }
}

void ParameterPanel::accept()
{
    if (auto valid = m_shown.matcher.validate(); !valid) {
        showMessage(QString::fromStdString(valid.error()), true);
        return;
    }
    if (auto reachable = checkReachable(m_shown, m_frameHeight); !reachable) {
        showMessage(QString::fromStdString(reachable.error()), true);
        return;
    }
    // Refused only when the ground mode itself changes: a mount typed in while the mode is off
    // is kept, so that an operator can give the mount first.
    if (m_shown.decision.ground.mode != m_accepted.decision.ground.mode
        || m_shown.decision.ground.mount() != m_accepted.decision.ground.mount()) {
        if (auto ground = checkGround(m_shown, m_calibration.has_value(), m_sourceMount); !ground) {
            showMessage(QString::fromStdString(ground.error()), true);
            return;
        }
    }
    showMessage({}, false);
    m_accepted = m_shown;
    emit settingsChanged(m_accepted);
}

void ParameterPanel::showMessage(const QString &message, bool error)
{
    m_message->setText(message);
    m_message->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
    m_message->setVisible(!message.isEmpty());
}

void ParameterPanel::setSettings(const Settings &settings)
{
    m_shown = settings;
    showValues();
    if (auto valid = m_shown.matcher.validate(); !valid) {
        showMessage(QString::fromStdString(valid.error()), true);
        return;
    }
    showMessage({}, false);
    m_accepted = m_shown;
}

void ParameterPanel::setCalibration(const std::optional<StereoCalibration> &calibration)
{
    m_calibration.reset();
    // Without a focal length and a baseline there is no distance to show.
    if (calibration) {
        const double fB = calibration->focalLength() * calibration->baseline();
        if (std::isfinite(fB) && fB > 0.0)
            m_calibration = calibration;
    }
    const bool wasFilling = m_filling;
    m_filling = true;
    showMetres();
    m_filling = wasFilling;
}

void ParameterPanel::setProfileDialogs(std::shared_ptr<ProfileDialogs> dialogs)
{
    m_dialogs = dialogs ? std::move(dialogs) : std::make_shared<FileProfileDialogs>();
}

void ParameterPanel::resetToDefaults()
{
    Settings defaults;
    // The map-file encoding is not tuned here; it describes the input and stays as it was.
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.group == "input")
            spec.write(defaults, spec.read(m_shown));
    }
    m_shown = defaults;
    showValues();
    accept();
}

void ParameterPanel::saveProfileAs()
{
    const QString suggested = m_lastProfilePath.isEmpty()
        ? QDir(ProfileLibrary::defaultFolder()).filePath(QStringLiteral("profile.json"))
        : m_lastProfilePath;
    QString path = m_dialogs->askSavePath(this, suggested);
    if (path.isEmpty())
        return;
    if (QFileInfo(path).suffix().isEmpty())
        path += QStringLiteral(".json");
    const auto saved = saveProfile(path, m_shown, QFileInfo(path).completeBaseName());
    const QString message = saved ? tr("Saved profile %1").arg(path) : QString::fromStdString(saved.error());
    if (saved)
        m_lastProfilePath = path;
    showMessage(message, !saved);
    emit profileMessage(message);
}

void ParameterPanel::loadProfileFrom()
{
    const QString path = m_dialogs->askOpenPath(this);
    if (path.isEmpty())
        return;
    const auto loaded = loadProfile(path, m_accepted);
    if (!loaded) {
        const QString message = QString::fromStdString(loaded.error());
        showMessage(message, true);
        emit profileMessage(message);
        return;
    }
    m_lastProfilePath = path;
    m_shown = *loaded;
    showValues();
    accept();
    const QString message = tr("Loaded profile %1").arg(path);
    showMessage(message, false);
    emit profileMessage(message);
}

} // namespace stereoavoid
