// The tuning panel built from the parameter table: one editor per row, live edits within the
// table's ranges, matcher defaults, refused combinations, T in metres and profiles.
#include "core/calibration/CalibrationReader.h"
#include "core/settings/ParameterTable.h"
#include "ui/ParameterPanel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <vector>

using namespace stereoavoid;

namespace {

const char *const kBumblebee = STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml";

QString qs(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

// Settings agree when every row of the table reads the same from both (as text: an unset mount
// reads NaN, which equals nothing).
bool sameSettings(const Settings &a, const Settings &b)
{
    for (const ParameterSpec &spec : parameterTable()) {
        if (spec.format(spec.read(a)) != spec.format(spec.read(b)))
            return false;
    }
    return true;
}

double numberOf(const Settings &s, const char *key) { return std::get<double>(findParameter(key)->read(s)); }

Settings tunedSettings()
{
    Settings s;
    s.decision.method = DecisionMethod::Threshold;
    s.decision.threshold = 87.25;
    s.decision.rate = 0.35;
    s.decision.invalid = InvalidPolicy::Exclude;
    s.decision.band = Band{0.25, 0.9};
    s.matcher = MatcherParameters::defaultsFor(MatcherKind::SemiGlobal);
    s.matcher.blockSize = 7;
    s.matcher.range = SearchRange{16, 128};
    s.matcher.p1 = 100;
    s.matcher.p2 = 900;
    return s;
}

// Records what the panel emits, so that a test can read the values and count them.
struct Emitted {
    explicit Emitted(ParameterPanel &panel)
    {
        QObject::connect(&panel, &ParameterPanel::settingsChanged,
                         [this](const Settings &s) { values.push_back(s); });
    }
    std::vector<Settings> values;
};

// Answers the profile dialogs with fixed paths, and counts the questions.
class FakeProfileDialogs : public ProfileDialogs
{
public:
    QString askSavePath(QWidget *, const QString &suggested) override
    {
        ++saveAsked;
        lastSuggested = suggested;
        return savePath;
    }
    QString askOpenPath(QWidget *) override
    {
        ++openAsked;
        return openPath;
    }

    QString savePath;
    QString openPath;
    QString lastSuggested;
    int saveAsked = 0;
    int openAsked = 0;
};

void writeFile(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    QCOMPARE(file.write(bytes), bytes.size());
}

} // namespace

class TestParameterPanel : public QObject
{
    Q_OBJECT

private slots:
    void hasAnEditorForEveryTuningRow_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<bool>("shown");
        for (const ParameterSpec &spec : parameterTable())
            QTest::newRow(std::string(spec.key).c_str()) << qs(spec.key) << (spec.group != "input");
    }

    void hasAnEditorForEveryTuningRow()
    {
        QFETCH(QString, key);
        QFETCH(bool, shown);
        ParameterPanel panel;
        auto *editor = panel.findChild<QWidget *>(key);
        QCOMPARE(editor != nullptr, shown);
        if (!shown)
            return;
        const ParameterSpec *spec = findParameter(key.toStdString());
        QVERIFY2(editor->toolTip().contains(qs(spec->help).toHtmlEscaped()), qPrintable(editor->toolTip()));
        QVERIFY2(editor->toolTip().contains(QString::fromStdString(spec->allowed()).toHtmlEscaped()),
                 qPrintable(editor->toolTip()));
        switch (spec->kind) {
        case ParameterKind::Integer:
            QVERIFY(qobject_cast<QSpinBox *>(editor));
            QVERIFY(panel.findChild<QSlider *>(key + "-slider"));
            break;
        case ParameterKind::Real:
            QVERIFY(qobject_cast<QDoubleSpinBox *>(editor));
            QVERIFY(panel.findChild<QSlider *>(key + "-slider"));
            break;
        case ParameterKind::Choice:
            QCOMPARE(qobject_cast<QComboBox *>(editor)->count(), static_cast<int>(spec->choices.size()));
            break;
        case ParameterKind::Fractions:
            QVERIFY(panel.findChild<QDoubleSpinBox *>(key + "-top"));
            QVERIFY(panel.findChild<QDoubleSpinBox *>(key + "-bottom"));
            break;
        }
    }

    void groupsFollowTheTable()
    {
        ParameterPanel panel;
        auto *decision = panel.findChild<QGroupBox *>("group-decision");
        auto *stereo = panel.findChild<QGroupBox *>("group-stereo");
        QVERIFY(decision && stereo);
        QVERIFY(!panel.findChild<QGroupBox *>("group-input"));
        QVERIFY(decision->isAncestorOf(panel.findChild<QWidget *>("threshold")));
        QVERIFY(stereo->isAncestorOf(panel.findChild<QWidget *>("block-size")));
        panel.resize(400, 700);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QVERIFY(decision->mapTo(&panel, QPoint()).y() < stereo->mapTo(&panel, QPoint()).y());
    }

    void labelsCarryTheUnit()
    {
        ParameterPanel panel;
        QStringList labels;
        for (QLabel *label : panel.findChildren<QLabel *>())
            labels << label->text();
        QVERIFY2(labels.contains("Threshold T (px)"), qPrintable(labels.join(" | ")));
        QVERIFY2(labels.contains("Rate r"), qPrintable(labels.join(" | ")));
        QVERIFY2(labels.contains("Uniqueness ratio (%)"), qPrintable(labels.join(" | ")));
    }

    // In a dock on a 1024x768 screen: the rows scroll, and the image keeps over half the width.
    void fitsASmallScreen()
    {
        const auto calibration = readCalibration(kBumblebee);
        QVERIFY(calibration);
        ParameterPanel panel;
        panel.setCalibration(*calibration); // the widest threshold row
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        const QSize minimum = panel.minimumSizeHint();
        QVERIFY2(minimum.height() <= 400, qPrintable(QString::number(minimum.height())));
        QVERIFY2(minimum.width() <= 480, qPrintable(QString::number(minimum.width())));
        // Never a horizontal scroll bar that hides the values: the panel is as wide as its rows.
        auto *content = panel.findChild<QWidget *>("parameterScroll")->findChild<QWidget *>("parameterRows");
        QVERIFY(content);
        panel.resize(minimum.width(), 500);
        QTRY_VERIFY(content->width() >= content->minimumSizeHint().width());
    }

    void setSettingsRoundTrip()
    {
        ParameterPanel panel;
        Emitted emitted(panel);
        const Settings s = tunedSettings();
        panel.setSettings(s);
        QVERIFY(emitted.values.empty()); // filling the widgets is not an edit
        QVERIFY(sameSettings(panel.settings(), s));
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("threshold")->value(), 87.25);
        QCOMPARE(panel.findChild<QComboBox *>("matcher")->currentText(), QStringLiteral("sgbm"));
        QCOMPARE(panel.findChild<QComboBox *>("method")->currentText(), QStringLiteral("threshold"));
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 7);
        QCOMPARE(panel.findChild<QSpinBox *>("num-disparities")->value(), 128);
        QCOMPARE(panel.findChild<QSlider *>("threshold-slider")->value(), 87);
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("band-top")->value(), 0.25);
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("band-bottom")->value(), 0.9);
        QVERIFY(panel.findChild<QLabel *>("message")->isHidden());
    }

    void editEmitsOnce_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<double>("value");
        QTest::newRow("threshold T") << "threshold" << 80.5;
        QTest::newRow("rate r") << "rate" << 0.125;
        QTest::newRow("number of disparities") << "num-disparities" << 128.0;
        QTest::newRow("block size") << "block-size" << 21.0;
        QTest::newRow("minimum disparity, negative") << "min-disparity" << -16.0;
        QTest::newRow("left-right check off") << "disp12-max-diff" << -1.0;
    }

    void editEmitsOnce()
    {
        QFETCH(QString, key);
        QFETCH(double, value);
        ParameterPanel panel;
        Emitted emitted(panel);
        if (auto *real = panel.findChild<QDoubleSpinBox *>(key))
            real->setValue(value);
        else
            panel.findChild<QSpinBox *>(key)->setValue(static_cast<int>(value));
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(numberOf(emitted.values[0], key.toLatin1().constData()), value);
        QVERIFY(sameSettings(panel.settings(), emitted.values[0]));
    }

    void sliderAndChoiceEditsEmitOnce()
    {
        ParameterPanel panel;
        Emitted emitted(panel);
        auto *slider = panel.findChild<QSlider *>("threshold-slider");
        slider->setValue(60);
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(emitted.values[0].decision.threshold, 60.0);
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("threshold")->value(), 60.0); // kept in step

        panel.findChild<QComboBox *>("method")->setCurrentText("mean");
        QCOMPARE(emitted.values.size(), std::size_t(2));
        QVERIFY(emitted.values[1].decision.method == DecisionMethod::Mean);
        QCOMPARE(emitted.values[1].decision.threshold, 60.0);
    }

    void typingAValueEmitsOnceOnEnter()
    {
        ParameterPanel panel;
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        Emitted emitted(panel);
        auto *spin = panel.findChild<QDoubleSpinBox *>("threshold");
        spin->setFocus();
        spin->selectAll();
        QTest::keyClicks(spin, "95");
        QVERIFY(emitted.values.empty()); // no half-typed "9"
        QTest::keyClick(spin, Qt::Key_Return);
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(emitted.values[0].decision.threshold, 95.0);
    }

    void clampsToTheTableRange_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<double>("value");
        QTest::addColumn<double>("expected");
        QTest::addColumn<bool>("works"); // false: clamped, then refused as unreachable (SPEC 4a)
        QTest::newRow("T 5000 gives 1024, beyond any search range") << "threshold" << 5000.0 << 1024.0 << false;
        QTest::newRow("T -3 gives 0") << "threshold" << -3.0 << 0.0 << true;
        QTest::newRow("r 1.5 gives 1") << "rate" << 1.5 << 1.0 << true;
        QTest::newRow("r -0.2 gives 0") << "rate" << -0.2 << 0.0 << true;
        QTest::newRow("disparities 5000 give 1024") << "num-disparities" << 5000.0 << 1024.0 << true;
        QTest::newRow("minimum disparity -5000 gives -1024, a range below T")
            << "min-disparity" << -5000.0 << -1024.0 << false;
        QTest::newRow("pre-filter cap 99 gives 63") << "pre-filter-cap" << 99.0 << 63.0 << true;
    }

    void clampsToTheTableRange()
    {
        QFETCH(QString, key);
        QFETCH(double, value);
        QFETCH(double, expected);
        QFETCH(bool, works);
        ParameterPanel panel;
        Emitted emitted(panel);
        if (auto *real = panel.findChild<QDoubleSpinBox *>(key)) {
            real->setValue(value);
            QCOMPARE(real->value(), expected);
        } else {
            auto *integer = panel.findChild<QSpinBox *>(key);
            integer->setValue(static_cast<int>(value));
            QCOMPARE(integer->value(), static_cast<int>(expected));
        }
        if (!works) {
            QVERIFY(emitted.values.empty());
            QVERIFY(panel.findChild<QLabel *>("message")->text().contains(QLatin1String("can never be exceeded")));
            return;
        }
        QCOMPARE(numberOf(panel.settings(), key.toLatin1().constData()), expected);
        QCOMPARE(emitted.values.size(), std::size_t(1));
    }

    void snapsToOddAndMultiples_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<int>("value");
        QTest::addColumn<int>("expected");
        QTest::newRow("block size 8 becomes odd: 9") << "block-size" << 8 << 9;
        QTest::newRow("block size 12 becomes 13") << "block-size" << 12 << 13;
        QTest::newRow("block size 254 becomes 255") << "block-size" << 254 << 255;
        QTest::newRow("pre-filter size 6 becomes 7") << "pre-filter-size" << 6 << 7;
        QTest::newRow("100 disparities become 96") << "num-disparities" << 100 << 96;
        QTest::newRow("120 disparities become 128") << "num-disparities" << 120 << 128;
        QTest::newRow("1020 disparities become 1024") << "num-disparities" << 1020 << 1024;
    }

    void snapsToOddAndMultiples()
    {
        QFETCH(QString, key);
        QFETCH(int, value);
        QFETCH(int, expected);
        ParameterPanel panel;
        Settings low;
        low.decision.threshold = 10.0; // reachable by the smallest search ranges here
        panel.setSettings(low);
        Emitted emitted(panel);
        auto *spin = panel.findChild<QSpinBox *>(key);
        spin->setValue(value);
        QCOMPARE(spin->value(), expected);
        QCOMPARE(numberOf(panel.settings(), key.toLatin1().constData()), double(expected));
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(numberOf(emitted.values[0], key.toLatin1().constData()), double(expected));
    }

    void stepsAndSliderStayOnTheGrid_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<int>("minimum");
        QTest::addColumn<int>("step");
        QTest::newRow("block size: odd from 1") << "block-size" << 1 << 2;
        QTest::newRow("pre-filter size: odd from 5") << "pre-filter-size" << 5 << 2;
        QTest::newRow("disparities: multiples of 16") << "num-disparities" << 16 << 16;
        QTest::newRow("speckle range: every whole number") << "speckle-range" << 0 << 1;
    }

    void stepsAndSliderStayOnTheGrid()
    {
        QFETCH(QString, key);
        QFETCH(int, minimum);
        QFETCH(int, step);
        ParameterPanel panel;
        Settings low;
        low.decision.threshold = 10.0;
        panel.setSettings(low);
        auto *spin = panel.findChild<QSpinBox *>(key);
        QCOMPARE(spin->minimum(), minimum);
        QCOMPARE(spin->singleStep(), step);
        auto *slider = panel.findChild<QSlider *>(key + "-slider");
        slider->setValue(slider->minimum() + 3);
        QCOMPARE(spin->value(), minimum + 3 * step);
        QCOMPARE(numberOf(panel.settings(), key.toLatin1().constData()), double(minimum + 3 * step));
    }

    void bandKeepsTopAboveBottom()
    {
        ParameterPanel panel;
        Settings s;
        s.decision.band = Band{0.2, 0.9};
        panel.setSettings(s);
        auto *top = panel.findChild<QDoubleSpinBox *>("band-top");
        auto *bottom = panel.findChild<QDoubleSpinBox *>("band-bottom");
        top->setValue(0.95);
        QVERIFY2(top->value() < 0.9, qPrintable(QString::number(top->value())));
        QVERIFY(panel.settings().decision.band.top < panel.settings().decision.band.bottom);
        QCOMPARE(panel.settings().decision.band.bottom, 0.9);

        top->setValue(0.3);
        bottom->setValue(0.1);
        QVERIFY2(bottom->value() > 0.3, qPrintable(QString::number(bottom->value())));
        QCOMPARE(panel.settings().decision.band.top, 0.3);
        QVERIFY(panel.settings().decision.band.top < panel.settings().decision.band.bottom);

        bottom->setValue(0.75);
        QCOMPARE(panel.settings().decision.band.bottom, 0.75);
    }

    void matcherSwitchLoadsItsDefaults()
    {
        ParameterPanel panel;
        Settings s;
        s.matcher.blockSize = 21;
        s.matcher.range = SearchRange{0, 128};
        panel.setSettings(s);
        Emitted emitted(panel);

        panel.findChild<QComboBox *>("matcher")->setCurrentText("sgbm");
        QCOMPARE(emitted.values.size(), std::size_t(1));
        const MatcherParameters &m = emitted.values[0].matcher;
        QVERIFY(m.kind == MatcherKind::SemiGlobal);
        QCOMPARE(m.blockSize, 3);
        QCOMPARE(m.preFilterCap, 63);
        QCOMPARE(m.uniquenessRatio, 10);
        QCOMPARE(m.range.numDisparities, 128); // the search range is kept
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 3);
        QCOMPARE(panel.findChild<QSpinBox *>("pre-filter-cap")->value(), 63);
        QCOMPARE(panel.findChild<QSlider *>("block-size-slider")->value(), 1); // 3 = 1 + 1 x 2

        panel.findChild<QComboBox *>("matcher")->setCurrentText("bm");
        QCOMPARE(emitted.values.size(), std::size_t(2));
        QCOMPARE(emitted.values[1].matcher.blockSize, 15);
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 15);
    }

    void refusesAnInvalidCombination_data()
    {
        QTest::addColumn<QString>("matcher");
        QTest::addColumn<QString>("key");
        QTest::addColumn<int>("value");
        QTest::addColumn<QString>("message");
        QTest::newRow("bm with a 3 px block") << "bm" << "block-size" << 3 << "--block-size: 3 is too small";
        QTest::newRow("sgbm with P2 below P1") << "sgbm" << "p2" << 100 << "--p2: 100 must be greater";
    }

    // SPEC 4a: a change that would make T unreachable or the band empty is refused with the
    // command line's message, and the last good settings stay in force.
    void refusesSettingsThatCannotWork_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<double>("value");
        QTest::addColumn<QString>("message");
        QTest::newRow("T at the largest disparity") << "threshold" << 255.0 << "--threshold: T = 255 px can never be exceeded";
        QTest::newRow("a search range that ends below T") << "num-disparities" << 64.0 << "T must be below 63 px";
        QTest::newRow("a band of no row") << "band-bottom" << 0.501 << "holds no row of the 480-row";
    }

    void refusesSettingsThatCannotWork()
    {
        QFETCH(QString, key);
        QFETCH(double, value);
        QFETCH(QString, message);
        ParameterPanel panel;
        Settings s;
        s.decision.band = Band{0.5, 1.0};
        panel.setSettings(s);
        panel.setFrameHeight(480);
        panel.show();
        Emitted emitted(panel);
        auto *label = panel.findChild<QLabel *>("message");
        if (key == "threshold")
            panel.findChild<QDoubleSpinBox *>("threshold")->setValue(value);
        else if (key == "num-disparities")
            panel.findChild<QSpinBox *>("num-disparities")->setValue(int(value));
        else
            panel.findChild<QDoubleSpinBox *>("band-bottom")->setValue(value);
        QVERIFY(emitted.values.empty());
        QVERIFY(!label->isHidden());
        QVERIFY2(label->text().contains(message), qPrintable(label->text()));
        QVERIFY(sameSettings(panel.settings(), s)); // the last good settings
    }

    // SPEC 4b in the panel: a ground mode without the mount or a calibration is refused with the
    // message; a mount typed in first, or one the source knows, lets it through.
    void groundNeedsAMount()
    {
        ParameterPanel panel;
        panel.setSettings(Settings{});
        panel.show();
        Emitted emitted(panel);
        auto *label = panel.findChild<QLabel *>("message");
        auto *mode = panel.findChild<QComboBox *>("ground");
        auto *height = panel.findChild<QDoubleSpinBox *>("camera-height");
        auto *pitch = panel.findChild<QDoubleSpinBox *>("camera-pitch");
        QVERIFY(mode && height && pitch);
        QCOMPARE(height->text(), QStringLiteral("not given"));
        QCOMPARE(pitch->text(), QStringLiteral("not given"));

        mode->setCurrentIndex(mode->findText("model"));
        QVERIFY(emitted.values.empty());
        QVERIFY2(label->text().contains("--camera-height"), qPrintable(label->text()));
        QVERIFY(panel.settings().decision.ground.mode == GroundMode::Off);

        height->setValue(0.3);
        pitch->setValue(25.0);
        // Given now, but no calibration yet.
        QVERIFY2(label->text().contains("calibration"), qPrintable(label->text()));
        auto calibration = readCalibration(STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml");
        QVERIFY(calibration);
        panel.setCalibration(*calibration);
        mode->setCurrentIndex(mode->findText("fit"));
        mode->setCurrentIndex(mode->findText("model"));
        QVERIFY(!emitted.values.empty());
        const GroundParameters &ground = panel.settings().decision.ground;
        QVERIFY(ground.mode == GroundMode::Model);
        QVERIFY(ground.mount() == (CameraMount{0.3, 25.0}));

        // The lowest position is "not given" again; with a simulated camera's mount that is fine.
        ParameterPanel sim;
        sim.setSettings(Settings{});
        sim.setCalibration(*calibration);
        sim.setSourceMount(CameraMount{0.4, 10.0});
        QCOMPARE(sim.findChild<QDoubleSpinBox *>("camera-height")->text(), QStringLiteral("source's 0.40 m"));
        Emitted simEmitted(sim);
        sim.findChild<QComboBox *>("ground")->setCurrentIndex(2); // fit
        QCOMPARE(simEmitted.values.size(), std::size_t(1));
        QVERIFY(sim.settings().decision.ground.mode == GroundMode::Fit);
        QVERIFY(!sim.settings().decision.ground.heightM);
    }

    void refusesAnInvalidCombination()
    {
        QFETCH(QString, matcher);
        QFETCH(QString, key);
        QFETCH(int, value);
        QFETCH(QString, message);
        ParameterPanel panel;
        Settings s;
        s.matcher = MatcherParameters::defaultsFor(*matcherKindFromString(matcher.toStdString()));
        s.matcher.p1 = 500;
        s.matcher.p2 = 2000;
        panel.setSettings(s);
        panel.show();
        Emitted emitted(panel);
        auto *label = panel.findChild<QLabel *>("message");

        panel.findChild<QSpinBox *>(key)->setValue(value);
        QVERIFY(emitted.values.empty());
        QVERIFY(!label->isHidden());
        QVERIFY2(label->text().contains(message), qPrintable(label->text()));
        QVERIFY(sameSettings(panel.settings(), s)); // the last valid settings

        // Another edit while the combination is still invalid is not emitted either.
        panel.findChild<QDoubleSpinBox *>("threshold")->setValue(90.0);
        QVERIFY(emitted.values.empty());

        // Putting it right emits the whole edited settings and clears the message.
        panel.findChild<QSpinBox *>(key)->setValue(key == "p2" ? 3001 : 7);
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QVERIFY(label->isHidden());
        QCOMPARE(emitted.values[0].decision.threshold, 90.0);
        QCOMPARE(numberOf(emitted.values[0], key.toLatin1().constData()), key == "p2" ? 3001.0 : 7.0);
    }

    void setSettingsWithAnInvalidCombinationShowsTheMessage()
    {
        ParameterPanel panel;
        Emitted emitted(panel);
        Settings s;
        s.matcher.blockSize = 3;
        panel.setSettings(s);
        QVERIFY(emitted.values.empty());
        QVERIFY(panel.findChild<QLabel *>("message")->text().contains("--block-size"));
        QCOMPARE(panel.settings().matcher.blockSize, 15);
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 3); // shown as given
    }

    void thresholdInMetres()
    {
        const auto calibration = readCalibration(kBumblebee);
        QVERIFY2(calibration, calibration ? "" : calibration.error().c_str());
        const double fB = calibration->focalLength() * calibration->baseline();
        QVERIFY(fB > 0.0);

        ParameterPanel panel;
        auto *metres = panel.findChild<QDoubleSpinBox *>("threshold-metres");
        QVERIFY(metres);
        QVERIFY(metres->isHidden()); // no calibration, no distance
        panel.setCalibration(*calibration);
        QVERIFY(!metres->isHidden());
        QVERIFY(qAbs(metres->value() - fB / 120.0) < 0.005);
        QVERIFY(metres->prefix().contains(QStringLiteral("≈")));
        QCOMPARE(metres->suffix(), QStringLiteral(" m"));

        Emitted emitted(panel);
        metres->setValue(0.5);
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(emitted.values[0].decision.threshold, fB / 0.5);
        QCOMPARE(panel.settings().decision.threshold, fB / 0.5);
        QVERIFY(qAbs(panel.findChild<QDoubleSpinBox *>("threshold")->value() - fB / 0.5) < 0.005);
        QCOMPARE(metres->value(), 0.5);

        // And back: pixels show as metres.
        panel.findChild<QDoubleSpinBox *>("threshold")->setValue(200.0);
        QVERIFY2(qAbs(metres->value() - fB / 200.0) < 0.005, qPrintable(QString::number(metres->value())));
        QCOMPARE(emitted.values.size(), std::size_t(2));

        // A distance nearer than the search range reaches is refused; 200 px stays in force.
        metres->setValue(0.01);
        QCOMPARE(panel.settings().decision.threshold, 200.0);
        QVERIFY(panel.findChild<QLabel *>("message")->text().contains(QLatin1String("can never be exceeded")));

        panel.setCalibration(std::nullopt);
        QVERIFY(metres->isHidden());
    }

    // A downscale change keeps T's distance when calibrated (the focal length in processed pixels
    // changes with the factor) and says what T in pixels became; uncalibrated, T scales with the image.
    void downscaleKeepsTheDistanceOfT()
    {
        const auto calibration = readCalibration(kBumblebee);
        QVERIFY(calibration);
        const double fB = calibration->focalLength() * calibration->baseline();
        ParameterPanel panel;
        panel.setCalibration(*calibration);
        auto *metres = panel.findChild<QDoubleSpinBox *>("threshold-metres");
        auto *threshold = panel.findChild<QDoubleSpinBox *>("threshold");
        auto *downscale = panel.findChild<QComboBox *>("downscale");
        QVERIFY(metres && threshold && downscale);
        metres->setValue(0.8);
        const double full = panel.settings().decision.threshold;
        QVERIFY(qAbs(full - fB / 0.8) < 1e-9);

        Emitted emitted(panel);
        downscale->setCurrentText(QStringLiteral("2"));
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QCOMPARE(emitted.values[0].downscale, 2);
        QVERIFY(qAbs(emitted.values[0].decision.threshold - full / 2.0) < 1e-9);
        QCOMPARE(emitted.values[0].matcher.range.numDisparities, 128);
        QVERIFY2(qAbs(metres->value() - 0.8) < 0.005, qPrintable(QString::number(metres->value())));
        QVERIFY(qAbs(threshold->value() - full / 2.0) < 0.005);
        const QString said = panel.findChild<QLabel *>("message")->text();
        QVERIFY2(said.contains(QStringLiteral("T %1 px at full size is %2 px at 1/2")
                                   .arg(QString::number(full, 'g', 4), QString::number(full / 2.0, 'g', 4)))
                     && said.contains(QLatin1String("0.80 m, kept")),
                 qPrintable(said));

        // A distance entered at 1/2 is in processed pixels: half the full-size disparity.
        metres->setValue(0.5);
        QVERIFY(qAbs(panel.settings().decision.threshold - fB / 0.5 / 2.0) < 1e-9);

        // Uncalibrated: T follows the image.
        ParameterPanel plain;
        plain.findChild<QComboBox *>("downscale")->setCurrentText(QStringLiteral("4"));
        QCOMPARE(plain.settings().decision.threshold, 30.0);
        QCOMPARE(plain.settings().matcher.range.numDisparities, 64);
        const QString plainSaid = plain.findChild<QLabel *>("message")->text();
        QVERIFY2(plainSaid.contains(QLatin1String("T 120 px at full size is 30 px at 1/4")), qPrintable(plainSaid));
    }

    void resetToDefaults()
    {
        ParameterPanel panel;
        Settings s = tunedSettings();
        s.disparityEncoding.scale = 256.0; // describes the input: not a tuning value
        panel.setSettings(s);
        Emitted emitted(panel);
        panel.findChild<QPushButton *>("reset-defaults")->click();
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QVERIFY(emitted.values[0].decision == DecisionParameters{});
        QVERIFY(emitted.values[0].matcher == MatcherParameters{});
        QCOMPARE(emitted.values[0].disparityEncoding.scale, 256.0);
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("threshold")->value(), 120.0);
        QCOMPARE(panel.findChild<QComboBox *>("matcher")->currentText(), QStringLiteral("sad"));
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 15);
    }

    void resetClearsARefusedCombination()
    {
        ParameterPanel panel;
        panel.findChild<QSpinBox *>("block-size")->setValue(3);
        QVERIFY(!panel.findChild<QLabel *>("message")->isHidden());
        panel.resetToDefaults();
        QVERIFY(panel.findChild<QLabel *>("message")->isHidden());
        QCOMPARE(panel.findChild<QSpinBox *>("block-size")->value(), 15);
    }

    void profileRoundTrip()
    {
        QTemporaryDir dir;
        auto dialogs = std::make_shared<FakeProfileDialogs>();
        dialogs->savePath = dir.filePath("garden"); // no suffix: .json is added
        dialogs->openPath = dir.filePath("garden.json");

        ParameterPanel saver;
        saver.setProfileDialogs(dialogs);
        saver.setSettings(tunedSettings());
        QSignalSpy saverMessages(&saver, &ParameterPanel::profileMessage);
        saver.findChild<QPushButton *>("save-profile")->click();
        QCOMPARE(dialogs->saveAsked, 1);
        QVERIFY2(dialogs->lastSuggested.endsWith(".json"), qPrintable(dialogs->lastSuggested));
        QVERIFY(QFileInfo::exists(dir.filePath("garden.json")));
        QCOMPARE(saverMessages.size(), 1);
        QVERIFY2(saverMessages[0][0].toString().contains(dir.filePath("garden.json")),
                 qPrintable(saverMessages[0][0].toString()));

        ParameterPanel loader;
        loader.setProfileDialogs(dialogs);
        Emitted emitted(loader);
        QSignalSpy loaderMessages(&loader, &ParameterPanel::profileMessage);
        loader.findChild<QPushButton *>("load-profile")->click();
        QCOMPARE(dialogs->openAsked, 1);
        QCOMPARE(emitted.values.size(), std::size_t(1));
        QVERIFY(sameSettings(emitted.values[0], tunedSettings()));
        QVERIFY(sameSettings(loader.settings(), tunedSettings()));
        QCOMPARE(loader.findChild<QComboBox *>("matcher")->currentText(), QStringLiteral("sgbm"));
        QCOMPARE(loader.findChild<QDoubleSpinBox *>("threshold")->value(), 87.25);
        QCOMPARE(loaderMessages.size(), 1);
        QVERIFY(loaderMessages[0][0].toString().contains("Loaded"));
    }

    void cancelledDialogsChangeNothing()
    {
        auto dialogs = std::make_shared<FakeProfileDialogs>(); // empty paths: cancelled
        ParameterPanel panel;
        panel.setProfileDialogs(dialogs);
        Emitted emitted(panel);
        QSignalSpy messages(&panel, &ParameterPanel::profileMessage);
        panel.saveProfileAs();
        panel.loadProfileFrom();
        QCOMPARE(dialogs->saveAsked, 1);
        QCOMPARE(dialogs->openAsked, 1);
        QVERIFY(emitted.values.empty());
        QCOMPARE(messages.size(), 0);
        QVERIFY(panel.findChild<QLabel *>("message")->isHidden());
    }

    void badProfileKeepsTheSettings_data()
    {
        QTest::addColumn<QByteArray>("contents"); // "<none>": no such file
        QTest::addColumn<QString>("message");
        QTest::newRow("threshold out of range")
            << QByteArray(R"({"format": "stereoavoid-settings", "version": 1, "name": "field",
                              "parameters": {"rate": 0.5, "threshold": 5000}})")
            << "field 'threshold': 5000 is out of range; allowed: a number from 0 to 1024";
        QTest::newRow("even block size")
            << QByteArray(R"({"format": "stereoavoid-settings", "version": 1, "parameters": {"block-size": 8}})")
            << "field 'block-size': 8 is not odd";
        QTest::newRow("a future version")
            << QByteArray(R"({"format": "stereoavoid-settings", "version": 3, "parameters": {}})")
            << "field 'version': expected 1, found 3";
        QTest::newRow("not JSON") << QByteArray("threshold = 120") << "not JSON";
        QTest::newRow("missing file") << QByteArray("<none>") << "no such file";
    }

    void badProfileKeepsTheSettings()
    {
        QFETCH(QByteArray, contents);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath("field.json");
        if (contents != "<none>")
            writeFile(path, contents);
        auto dialogs = std::make_shared<FakeProfileDialogs>();
        dialogs->openPath = path;

        ParameterPanel panel;
        panel.setProfileDialogs(dialogs);
        panel.setSettings(tunedSettings());
        Emitted emitted(panel);
        QSignalSpy messages(&panel, &ParameterPanel::profileMessage);
        panel.findChild<QPushButton *>("load-profile")->click();

        auto *label = panel.findChild<QLabel *>("message");
        QVERIFY(!label->isHidden());
        QVERIFY2(label->text().startsWith(path + ": "), qPrintable(label->text()));
        QVERIFY2(label->text().contains(message), qPrintable(label->text()));
        QCOMPARE(messages.size(), 1);
        QCOMPARE(messages[0][0].toString(), label->text());
        QVERIFY(emitted.values.empty());
        QVERIFY(sameSettings(panel.settings(), tunedSettings()));
        QCOMPARE(panel.findChild<QDoubleSpinBox *>("rate")->value(), 0.35); // widgets untouched too
    }

    void savingARefusedCombinationWritesNothing()
    {
        QTemporaryDir dir;
        auto dialogs = std::make_shared<FakeProfileDialogs>();
        dialogs->savePath = dir.filePath("broken.json");
        ParameterPanel panel;
        panel.setProfileDialogs(dialogs);
        panel.findChild<QSpinBox *>("block-size")->setValue(3);
        panel.saveProfileAs();
        QVERIFY(!QFileInfo::exists(dialogs->savePath));
        QVERIFY2(panel.findChild<QLabel *>("message")->text().contains("not saved: --block-size"),
                 qPrintable(panel.findChild<QLabel *>("message")->text()));
    }

    void wheelOverAnUnfocusedEditorScrollsInstead()
    {
        ParameterPanel panel;
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        Emitted emitted(panel);
        auto *spin = panel.findChild<QDoubleSpinBox *>("threshold");
        QVERIFY(!spin->hasFocus());
        const QPointF at(spin->width() / 2.0, spin->height() / 2.0);
        QWheelEvent wheel(at, spin->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(spin, &wheel);
        QCOMPARE(spin->value(), 120.0);
        QVERIFY(emitted.values.empty());

        // In the editor the operator has chosen, the wheel still tunes.
        panel.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&panel));
        spin->setFocus();
        QTRY_VERIFY(spin->hasFocus());
        QWheelEvent focused(at, spin->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                            Qt::NoScrollPhase, false);
        QApplication::sendEvent(spin, &focused);
        QCOMPARE(spin->value(), 121.0);
        QCOMPARE(emitted.values.size(), std::size_t(1));
    }
};

QTEST_MAIN(TestParameterPanel)
#include "tst_parameterpanel.moc"
