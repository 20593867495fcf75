// The camera dock: rows from the camera's own features and ranges, changes applied at once, refusals shown.
#include "ui/CameraPanel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>

#include <vector>

using namespace stereoavoid;

namespace {

// Exposure with both modes (1..2047), gain manual only (0..24 dB, fractional), no shutter,
// white balance automatic only. Records every call.
class FakeCamera : public CameraControls
{
public:
    std::vector<CameraFeatureState> cameraFeatures() override
    {
        ++reads;
        return states;
    }
    std::expected<void, std::string> setCameraFeature(CameraFeature feature, const CameraFeatureValue &value) override
    {
        calls.push_back({feature, value});
        CameraFeatureState &state = states[static_cast<std::size_t>(feature)];
        if (auto allowed = checkCameraFeatureValue(state, value); !allowed)
            return allowed;
        if (refuseNext) {
            refuseNext = false;
            return std::unexpected(std::string("exposure: the camera did not answer"));
        }
        state.current = value;
        return {};
    }

    std::vector<CameraFeatureState> states{
        {CameraFeature::Exposure, true, "", true, true, 1, 2047, "", {true, 300, 0}},
        {CameraFeature::Gain, true, "", false, true, 0, 24, "dB", {false, 6.5, 0}},
        {CameraFeature::Shutter, false, "this camera has no shutter control", false, false, 0, 0, "", {}},
        {CameraFeature::WhiteBalance, true, "", true, false, 0, 0, "", {true, 0, 0}},
    };
    std::vector<std::pair<CameraFeature, CameraFeatureValue>> calls;
    int reads = 0;
    bool refuseNext = false;
};

template <typename T>
T *child(QWidget &panel, const char *name)
{
    T *widget = panel.findChild<T *>(QString::fromLatin1(name));
    if (!widget)
        qFatal("no widget %s", name);
    return widget;
}

} // namespace

class TestCameraPanel : public QObject
{
    Q_OBJECT

private slots:
    void withoutControlsEverythingIsDisabledAndSaysWhy()
    {
        CameraPanel panel;
        panel.setControls(nullptr, QStringLiteral("sample:bumblebee2"));
        QVERIFY2(panel.statusText().contains(QLatin1String("sample:bumblebee2 has no camera controls")),
                 qPrintable(panel.statusText()));
        for (const char *name : {"camera-exposure-auto", "camera-gain-auto", "camera-shutter-auto",
                                 "camera-white-balance-auto"})
            QVERIFY(!child<QCheckBox>(panel, name)->isEnabled());
        QVERIFY(!child<QDoubleSpinBox>(panel, "camera-exposure-value")->isEnabled());
        QVERIFY(!child<QSlider>(panel, "camera-gain-slider")->isEnabled());
        QCOMPARE(child<QLabel>(panel, "camera-exposure-reason")->text(), QStringLiteral("no camera controls"));
    }

    void rowsFollowTheCamera()
    {
        FakeCamera camera;
        CameraPanel panel;
        panel.setControls(&camera, QStringLiteral("dc1394:00b09d0100a1b2c3"));
        QCOMPARE(panel.statusText(), QStringLiteral("dc1394:00b09d0100a1b2c3"));

        // Exposure: both modes, automatic now, so the value waits.
        QVERIFY(child<QCheckBox>(panel, "camera-exposure-auto")->isEnabled());
        QVERIFY(child<QCheckBox>(panel, "camera-exposure-auto")->isChecked());
        auto *exposure = child<QDoubleSpinBox>(panel, "camera-exposure-value");
        QVERIFY(!exposure->isEnabled());
        QCOMPARE(exposure->minimum(), 1.0);
        QCOMPARE(exposure->maximum(), 2047.0);
        QCOMPARE(exposure->value(), 300.0);
        QCOMPARE(child<QSlider>(panel, "camera-exposure-slider")->maximum(), 2047);

        // Gain: manual only, in dB with fractions.
        QVERIFY(!child<QCheckBox>(panel, "camera-gain-auto")->isEnabled());
        QVERIFY(!child<QCheckBox>(panel, "camera-gain-auto")->isChecked());
        auto *gain = child<QDoubleSpinBox>(panel, "camera-gain-value");
        QVERIFY(gain->isEnabled());
        QCOMPARE(gain->maximum(), 24.0);
        QCOMPARE(gain->value(), 6.5);
        QCOMPARE(gain->suffix(), QStringLiteral(" dB"));
        QCOMPARE(child<QLabel>(panel, "camera-gain-reason")->text(), QStringLiteral("no automatic mode on this camera"));

        // Shutter: absent, with the camera's reason.
        QVERIFY(!child<QCheckBox>(panel, "camera-shutter-auto")->isEnabled());
        QVERIFY(!child<QDoubleSpinBox>(panel, "camera-shutter-value")->isEnabled());
        QCOMPARE(child<QLabel>(panel, "camera-shutter-reason")->text(),
                 QStringLiteral("this camera has no shutter control"));

        // White balance: automatic only.
        QVERIFY(child<QCheckBox>(panel, "camera-white-balance-auto")->isChecked());
        QVERIFY(!child<QCheckBox>(panel, "camera-white-balance-auto")->isEnabled());
        QVERIFY(!child<QDoubleSpinBox>(panel, "camera-white-balance-value2")->isEnabled());
        QVERIFY(camera.calls.empty()); // showing sets nothing
    }

    void changesGoToTheCameraAtOnce()
    {
        FakeCamera camera;
        CameraPanel panel;
        panel.setControls(&camera, QStringLiteral("v4l2:0"));
        QSignalSpy changed(&panel, &CameraPanel::cameraFeatureChanged);

        child<QCheckBox>(panel, "camera-exposure-auto")->setChecked(false);
        QCOMPARE(camera.calls.size(), std::size_t(1));
        QVERIFY(camera.calls[0].first == CameraFeature::Exposure);
        QVERIFY(camera.calls[0].second == (CameraFeatureValue{false, 300, 0}));
        auto *exposure = child<QDoubleSpinBox>(panel, "camera-exposure-value");
        QVERIFY(exposure->isEnabled());

        child<QSlider>(panel, "camera-exposure-slider")->setValue(1500);
        QCOMPARE(exposure->value(), 1500.0);
        QVERIFY(camera.calls.back().second == (CameraFeatureValue{false, 1500, 0}));

        child<QDoubleSpinBox>(panel, "camera-gain-value")->setValue(12.25);
        QVERIFY(camera.calls.back().first == CameraFeature::Gain);
        QCOMPARE(camera.calls.back().second.value, 12.25);
        QCOMPARE(changed.count(), 3);
        QVERIFY(panel.settings().exposure == (CameraFeatureValue{false, 1500, 0}));
        QVERIFY(panel.settings().gain == (CameraFeatureValue{false, 12.25, 0}));
        QVERIFY(!panel.settings().shutter);
        QVERIFY2(panel.statusText().contains(QLatin1String("gain set to 12.25")), qPrintable(panel.statusText()));
    }

    void aRefusalIsShownAndTheCamerasValuesComeBack()
    {
        FakeCamera camera;
        CameraPanel panel;
        panel.setControls(&camera, QStringLiteral("v4l2:0"));
        QSignalSpy errors(&panel, &CameraPanel::errorOccurred);
        QSignalSpy changed(&panel, &CameraPanel::cameraFeatureChanged);

        camera.refuseNext = true;
        child<QCheckBox>(panel, "camera-exposure-auto")->setChecked(false);
        QCOMPARE(errors.count(), 1);
        QCOMPARE(errors.at(0).at(0).toString(), QStringLiteral("exposure: the camera did not answer"));
        QCOMPARE(panel.statusText(), QStringLiteral("exposure: the camera did not answer"));
        QCOMPARE(changed.count(), 0);
        // The camera stayed automatic, and so does the row.
        QVERIFY(child<QCheckBox>(panel, "camera-exposure-auto")->isChecked());
        QVERIFY(!child<QDoubleSpinBox>(panel, "camera-exposure-value")->isEnabled());
        QVERIFY(panel.settings().empty());
    }

    void aNewSourceReplacesTheOld()
    {
        FakeCamera camera;
        CameraPanel panel;
        panel.setControls(&camera, QStringLiteral("v4l2:0"));
        child<QDoubleSpinBox>(panel, "camera-gain-value")->setValue(3);
        QVERIFY(!panel.settings().empty());
        const std::size_t calls = camera.calls.size();

        panel.setControls(nullptr, QStringLiteral("video:robot.avi"));
        QVERIFY(panel.settings().empty());
        QVERIFY(!child<QDoubleSpinBox>(panel, "camera-gain-value")->isEnabled());
        QVERIFY(panel.statusText().contains(QLatin1String("video:robot.avi has no camera controls")));
        QCOMPARE(camera.calls.size(), calls); // the old camera is not touched again
    }
};

QTEST_MAIN(TestCameraPanel)
#include "tst_camerapanel.moc"
