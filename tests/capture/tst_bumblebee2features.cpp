// The Bumblebee2's exposure, gain, shutter and white balance as camera controls, through the
// libdc1394 features of a simulated camera: ranges as the camera reports them, values that read
// back, refusals that change nothing, white balance on a monochrome stream, settings applied on
// open and again after a reconnection, and calls from another thread while a grab waits.
#include "FakeDc1394Bus.h"

#include "core/capture/CameraControls.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"

#include <QTemporaryDir>
#include <QTest>

#include <chrono>
#include <cmath>
#include <thread>

using namespace stereoavoid;
using namespace stereoavoid::testing;
using namespace std::chrono_literals;

Q_DECLARE_METATYPE(stereoavoid::CameraFeature)
Q_DECLARE_METATYPE(stereoavoid::CameraFeatureValue)
Q_DECLARE_METATYPE(stereoavoid::BayerPattern)

namespace {

CameraFeatureState stateOf(CameraControls &controls, CameraFeature feature)
{
    for (const CameraFeatureState &state : controls.cameraFeatures())
        if (state.feature == feature)
            return state;
    return {};
}

Dc1394Feature busFeature(CameraFeature feature)
{
    switch (feature) {
    case CameraFeature::Exposure: return Dc1394Feature::Exposure;
    case CameraFeature::Gain: return Dc1394Feature::Gain;
    case CameraFeature::Shutter: return Dc1394Feature::Shutter;
    case CameraFeature::WhiteBalance: return Dc1394Feature::WhiteBalance;
    }
    return Dc1394Feature::Exposure;
}

bool near(double a, double b)
{
    return std::abs(a - b) <= 1e-5 * std::max(1.0, std::abs(b));
}

CameraFeatureValue manual(double value, double value2 = 0.0)
{
    return CameraFeatureValue{false, value, value2};
}

} // namespace

class TestBumblebee2Features : public QObject
{
    Q_OBJECT

    QTemporaryDir m_cache; // where opened cameras save their factory calibration

private slots:
    void initTestCase()
    {
        QVERIFY(m_cache.isValid());
        qputenv("XDG_CACHE_HOME", m_cache.path().toLocal8Bit());
    }

    // Absolute units where the camera has them, register units where it has not.
    void rangesFromTheCamera()
    {
        auto bus = bumblebeeBus();
        bus->features[Dc1394Feature::Gain].absoluteCapable = false;
        bus->features[Dc1394Feature::Gain].absoluteOn = false;
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        CameraControls *controls = static_cast<FrameSource &>(camera).cameraControls();
        QVERIFY(controls == &camera);
        QCOMPARE(controls->cameraFeatures().size(), std::size_t(4));

        const CameraFeatureState exposure = stateOf(*controls, CameraFeature::Exposure);
        QVERIFY(exposure.available);
        QVERIFY(exposure.hasAuto && exposure.hasManual);
        QCOMPARE(exposure.unit, std::string("EV"));
        QVERIFY(near(exposure.minimum, -7.585) && near(exposure.maximum, 2.414));
        QVERIFY(exposure.current.automatic);
        QVERIFY(near(exposure.current.value, 0.5));

        const CameraFeatureState gain = stateOf(*controls, CameraFeature::Gain);
        QVERIFY(gain.available);
        QCOMPARE(gain.unit, std::string());
        QCOMPARE(gain.minimum, 220.0);
        QCOMPARE(gain.maximum, 1023.0);
        QVERIFY(!gain.current.automatic);
        QCOMPARE(gain.current.value, 300.0);

        const CameraFeatureState shutter = stateOf(*controls, CameraFeature::Shutter);
        QCOMPARE(shutter.unit, std::string("s"));
        QVERIFY(near(shutter.minimum, 1e-5) && near(shutter.maximum, 0.0666));
        QVERIFY(near(shutter.current.value, 0.01));

        const CameraFeatureState whiteBalance = stateOf(*controls, CameraFeature::WhiteBalance);
        QVERIFY(whiteBalance.available);
        QCOMPARE(whiteBalance.unit, std::string());
        QCOMPARE(whiteBalance.maximum, 1023.0);
        QCOMPARE(whiteBalance.current.value, 512.0);
        QCOMPARE(whiteBalance.current.value2, 640.0);
    }

    void setValueReadsBack_data()
    {
        QTest::addColumn<CameraFeature>("feature");
        QTest::addColumn<bool>("registerOnly");
        QTest::addColumn<bool>("automatic");
        QTest::addColumn<double>("value");
        QTest::addColumn<double>("value2");
        QTest::newRow("exposure 1.5 EV by hand") << CameraFeature::Exposure << false << false << 1.5 << 0.0;
        QTest::newRow("exposure at the camera's lowest, -7.585 EV") << CameraFeature::Exposure << false << false << -7.585 << 0.0;
        QTest::newRow("gain 6 dB") << CameraFeature::Gain << false << false << 6.0 << 0.0;
        QTest::newRow("gain 600 in register units (no absolute control)") << CameraFeature::Gain << true << false << 600.0 << 0.0;
        QTest::newRow("gain handed to the camera's auto mode") << CameraFeature::Gain << false << true << 0.0 << 0.0;
        QTest::newRow("shutter 0.02 s") << CameraFeature::Shutter << false << false << 0.02 << 0.0;
        QTest::newRow("white balance 500,700") << CameraFeature::WhiteBalance << false << false << 500.0 << 700.0;
    }

    void setValueReadsBack()
    {
        QFETCH(CameraFeature, feature);
        QFETCH(bool, registerOnly);
        QFETCH(bool, automatic);
        QFETCH(double, value);
        QFETCH(double, value2);
        auto bus = bumblebeeBus();
        if (registerOnly) {
            bus->features[busFeature(feature)].absoluteCapable = false;
            bus->features[busFeature(feature)].absoluteOn = false;
        }
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const CameraFeatureValue wanted{automatic, value, value2};
        const auto set = camera.setCameraFeature(feature, wanted);
        QVERIFY2(set, set ? "" : set.error().c_str());

        const CameraFeatureState state = stateOf(camera, feature);
        QCOMPARE(state.current.automatic, automatic);
        const Dc1394FeatureInfo inCamera = bus->featureNow(busFeature(feature));
        QCOMPARE(inCamera.automatic, automatic);
        if (automatic)
            return;
        QVERIFY2(near(state.current.value, value), qPrintable(QString::number(state.current.value)));
        if (feature == CameraFeature::WhiteBalance) {
            QCOMPARE(state.current.value2, value2);
            QCOMPARE(inCamera.value2, std::uint32_t(value2));
        }
        if (registerOnly || feature == CameraFeature::WhiteBalance) {
            QCOMPARE(inCamera.value, std::uint32_t(value));
        } else {
            QVERIFY(inCamera.absoluteOn);
            QVERIFY(near(inCamera.absoluteValue, value));
        }
    }

    void outOfRangeRefused_data()
    {
        QTest::addColumn<CameraFeature>("feature");
        QTest::addColumn<bool>("registerOnly");
        QTest::addColumn<CameraFeatureValue>("value");
        QTest::addColumn<QStringList>("words");
        QTest::newRow("exposure 5 EV: range -7.585 to 2.414 EV")
            << CameraFeature::Exposure << false << manual(5) << QStringList{"exposure", "5 EV", "-7.585 to 2.414 EV"};
        QTest::newRow("gain 30 dB: range 0 to 24 dB") << CameraFeature::Gain << false << manual(30) << QStringList{"gain", "0 to 24 dB"};
        QTest::newRow("gain 2000 register units: range 220 to 1023")
            << CameraFeature::Gain << true << manual(2000) << QStringList{"gain", "2000", "220 to 1023 (register units)"};
        QTest::newRow("gain 300.5 register units: not a whole value")
            << CameraFeature::Gain << true << manual(300.5) << QStringList{"gain", "not a whole", "220 to 1023"};
        QTest::newRow("shutter -1 s") << CameraFeature::Shutter << false << manual(-1) << QStringList{"shutter", "1e-05 to 0.0666 s"};
        QTest::newRow("white balance V/R 2000")
            << CameraFeature::WhiteBalance << false << manual(500, 2000) << QStringList{"white-balance", "V/R", "0 to 1023"};
        QTest::newRow("exposure NaN") << CameraFeature::Exposure << false << manual(std::nan("")) << QStringList{"exposure", "range"};
    }

    void outOfRangeRefused()
    {
        QFETCH(CameraFeature, feature);
        QFETCH(bool, registerOnly);
        QFETCH(CameraFeatureValue, value);
        QFETCH(QStringList, words);
        auto bus = bumblebeeBus();
        if (registerOnly) {
            bus->features[busFeature(feature)].absoluteCapable = false;
            bus->features[busFeature(feature)].absoluteOn = false;
        }
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const CameraFeatureState before = stateOf(camera, feature);
        const std::size_t writes = bus->featureWrites();
        const auto set = camera.setCameraFeature(feature, value);
        QVERIFY(!set);
        for (const QString &word : words)
            QVERIFY2(contains(set.error(), word.toUtf8().constData()), set.error().c_str());
        QCOMPARE(bus->featureWrites(), writes); // nothing written
        const CameraFeatureState after = stateOf(camera, feature);
        QCOMPARE(after.current, before.current);
    }

    void missingFeature()
    {
        auto bus = bumblebeeBus();
        bus->features.erase(Dc1394Feature::Shutter);
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const CameraFeatureState shutter = stateOf(camera, CameraFeature::Shutter);
        QVERIFY(!shutter.available);
        QVERIFY2(contains(shutter.unavailableReason, "no shutter control"), shutter.unavailableReason.c_str());
        const auto set = camera.setCameraFeature(CameraFeature::Shutter, manual(0.01));
        QVERIFY(!set);
        QVERIFY2(contains(set.error(), "shutter"), set.error().c_str());
        QVERIFY(stateOf(camera, CameraFeature::Gain).available);
    }

    // A MONO16 stream has no colour to balance, whatever the sensor; the camera still lists it.
    void whiteBalanceOnMono_data()
    {
        QTest::addColumn<BayerPattern>("sensor");
        QTest::addColumn<bool>("monoAsked");
        QTest::newRow("monochrome sensor (BB2-03S2M)") << BayerPattern::Mono << false;
        QTest::newRow("colour sensor streaming MONO16") << BayerPattern::RGGB << true;
    }

    void whiteBalanceOnMono()
    {
        QFETCH(BayerPattern, sensor);
        QFETCH(bool, monoAsked);
        auto bus = bumblebeeBus(sensor);
        Bumblebee2Options options = optionsFor(bus);
        if (monoAsked)
            options.coding = Bumblebee2Coding::Mono;
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        QVERIFY(bus->coding() == Dc1394Coding::Mono16);
        const CameraFeatureState whiteBalance = stateOf(camera, CameraFeature::WhiteBalance);
        QVERIFY(!whiteBalance.available);
        QVERIFY2(contains(whiteBalance.unavailableReason, "MONO16"), whiteBalance.unavailableReason.c_str());
        QVERIFY(stateOf(camera, CameraFeature::Exposure).available);
        const auto set = camera.setCameraFeature(CameraFeature::WhiteBalance, manual(500, 600));
        QVERIFY(!set);
        QVERIFY2(contains(set.error(), "white-balance") && contains(set.error(), "MONO16"), set.error().c_str());
        QCOMPARE(bus->featureWrites(), std::size_t(0));
    }

    void beforeOpen()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        for (const CameraFeatureState &state : camera.cameraFeatures()) {
            QVERIFY(!state.available);
            QVERIFY2(contains(state.unavailableReason, "not open"), state.unavailableReason.c_str());
        }
        const auto set = camera.setCameraFeature(CameraFeature::Gain, manual(6));
        QVERIFY(!set);
        QVERIFY2(contains(set.error(), "gain: the camera is not open"), set.error().c_str());
        QCOMPARE(bus->featureWrites(), std::size_t(0));
    }

    // What the command line asked for and what the window changed since both come back after
    // the camera was unplugged, which resets it to its power-on defaults.
    void settingsReappliedAfterReconnect()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.camera.exposure = manual(1.0);
        options.camera.whiteBalance = manual(400, 800);
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        QVERIFY(!bus->featureNow(Dc1394Feature::Exposure).automatic);
        QVERIFY(near(bus->featureNow(Dc1394Feature::Exposure).absoluteValue, 1.0));
        QCOMPARE(bus->featureNow(Dc1394Feature::WhiteBalance).value2, 800u);
        QVERIFY(camera.setCameraFeature(CameraFeature::Gain, manual(6.0)));
        bus->push(stereoFrame(1));
        QVERIFY(camera.grab(1s));

        bus->unplug();
        for (int i = 0; i < 3; ++i)
            QVERIFY(!camera.grab(200ms));
        QVERIFY(camera.status().state == SourceState::Reconnecting);
        QVERIFY(!stateOf(camera, CameraFeature::Gain).available);
        QVERIFY(!camera.setCameraFeature(CameraFeature::Gain, manual(8.0))); // not while away
        bus->replug();
        QVERIFY(bus->featureNow(Dc1394Feature::Exposure).automatic); // back at its defaults
        bus->push(stereoFrame(2));
        const auto back = camera.grab(2s);
        QVERIFY2(back, back ? "" : back.error().message.c_str());

        QVERIFY(!bus->featureNow(Dc1394Feature::Exposure).automatic);
        QVERIFY(near(bus->featureNow(Dc1394Feature::Exposure).absoluteValue, 1.0));
        QVERIFY(near(bus->featureNow(Dc1394Feature::Gain).absoluteValue, 6.0));
        QCOMPARE(bus->featureNow(Dc1394Feature::WhiteBalance).value, 400u);
        QCOMPARE(bus->featureNow(Dc1394Feature::WhiteBalance).value2, 800u);
        QVERIFY(near(stateOf(camera, CameraFeature::Gain).current.value, 6.0));
    }

    // A setting the camera cannot take ends the open with the camera's range, like any bad option.
    void settingRefusedOnOpen()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.camera.gain = manual(99);
        Bumblebee2Camera camera(options);
        const auto opened = camera.open();
        QVERIFY(!opened);
        QVERIFY2(contains(opened.error(), "gain") && contains(opened.error(), "0 to 24 dB"), opened.error().c_str());
        QVERIFY(!camera.isOpen());
        QCOMPARE(bus->openGuid(), std::uint64_t(0));
    }

    // The window's thread gets in while the capture thread waits in poll(): the device lock is
    // not held there. Were it held, the calls would wait until the grab timed out, and the frame
    // pushed after them would come too late for it.
    void callsWhileGrabWaits()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const std::size_t before = bus->captureFileDescriptorCalls();
        std::optional<std::expected<CapturedPair, GrabError>> result;
        std::thread grabber([&] { result = camera.grab(30s); });
        QTRY_VERIFY(bus->captureFileDescriptorCalls() > before); // the grab is on its way to poll()
        QVERIFY(camera.setCameraFeature(CameraFeature::Gain, manual(12.0)));
        QVERIFY(near(stateOf(camera, CameraFeature::Gain).current.value, 12.0));
        bus->push(stereoFrame(7));
        grabber.join();
        QVERIFY2(result && *result, result && !*result ? (*result).error().message.c_str() : "");
        QCOMPARE((*result)->timestampUs, std::int64_t(7));
    }
};

QTEST_APPLESS_MAIN(TestBumblebee2Features)
#include "tst_bumblebee2features.moc"
