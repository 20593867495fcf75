// Camera settings as texts, the checks every camera's controls share, the refusals of sources
// without controls, and the listing of cameras.
#include "core/capture/CameraControls.h"
#include "core/capture/CameraList.h"
#include "core/capture/SourceFactory.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <map>

using namespace stereoavoid;

Q_DECLARE_METATYPE(stereoavoid::CameraFeature)

namespace {

// A camera with exposure (auto and manual, 1..2047), gain (manual only, 0..24 dB), no shutter,
// and white balance (auto and manual, 0..1023).
class FakeCamera : public CameraControls
{
public:
    std::vector<CameraFeatureState> cameraFeatures() override { return states; }
    std::expected<void, std::string> setCameraFeature(CameraFeature feature, const CameraFeatureValue &value) override
    {
        for (CameraFeatureState &state : states) {
            if (state.feature != feature)
                continue;
            if (auto allowed = checkCameraFeatureValue(state, value); !allowed)
                return allowed;
            state.current = value;
            set[feature] = value;
            return {};
        }
        return std::unexpected(std::string("no such feature"));
    }

    std::vector<CameraFeatureState> states{
        {CameraFeature::Exposure, true, "", true, true, 1, 2047, "", {}},
        {CameraFeature::Gain, true, "", false, true, 0, 24, "dB", {false, 0, 0}},
        {CameraFeature::Shutter, false, "this camera has no shutter control", false, false, 0, 0, "", {}},
        {CameraFeature::WhiteBalance, true, "", true, true, 0, 1023, "", {}},
    };
    std::map<CameraFeature, CameraFeatureValue> set;
};

void writeText(const QString &path, const QByteArray &text)
{
    QDir().mkpath(QFileInfo(path).path());
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(text);
}

} // namespace

class TestCameraControls : public QObject
{
    Q_OBJECT

private slots:
    void featureNames()
    {
        QCOMPARE(toString(CameraFeature::Exposure), std::string_view("exposure"));
        QCOMPARE(toString(CameraFeature::WhiteBalance), std::string_view("white-balance"));
        for (const CameraFeature feature : kCameraFeatures)
            QVERIFY(cameraFeatureNamed(toString(feature)) == feature);
        QVERIFY(!cameraFeatureNamed("focus"));
    }

    void settingsByFeature()
    {
        CameraSettings s;
        QVERIFY(s.empty());
        s[CameraFeature::Shutter] = CameraFeatureValue{false, 3.0, 0.0};
        QVERIFY(s.shutter && s.shutter->value == 3.0);
        QVERIFY(!s.exposure && !s.gain && !s.whiteBalance);
        QVERIFY(!s.empty());
        const CameraSettings &c = s;
        QVERIFY(c[CameraFeature::Shutter] == s.shutter);
    }

    void parseAndFormat_data()
    {
        QTest::addColumn<CameraFeature>("feature");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("formatted"); // empty: refused

        QTest::newRow("auto") << CameraFeature::Exposure << "auto" << "auto";
        QTest::newRow("raw units") << CameraFeature::Gain << "250" << "250";
        QTest::newRow("absolute seconds") << CameraFeature::Shutter << "0.0125" << "0.0125";
        QTest::newRow("negative EV") << CameraFeature::Exposure << "-1.5" << "-1.5";
        QTest::newRow("spaces around") << CameraFeature::Gain << " 12 " << "12";
        QTest::newRow("white balance U,V") << CameraFeature::WhiteBalance << "512,640" << "512,640";
        QTest::newRow("white balance auto") << CameraFeature::WhiteBalance << "auto" << "auto";
        QTest::newRow("white balance one value") << CameraFeature::WhiteBalance << "512" << "";
        QTest::newRow("white balance three values") << CameraFeature::WhiteBalance << "1,2,3" << "";
        QTest::newRow("a word") << CameraFeature::Gain << "loud" << "";
        QTest::newRow("Auto is not auto") << CameraFeature::Gain << "Auto" << "";
        QTest::newRow("a unit") << CameraFeature::Shutter << "10ms" << "";
        QTest::newRow("not a number") << CameraFeature::Exposure << "nan" << "";
        QTest::newRow("empty") << CameraFeature::Exposure << "" << "";
    }

    void parseAndFormat()
    {
        QFETCH(CameraFeature, feature);
        QFETCH(QString, text);
        QFETCH(QString, formatted);
        const auto value = parseCameraFeatureValue(feature, text.toStdString());
        if (formatted.isEmpty()) {
            QVERIFY(!value);
            QVERIFY2(value.error().starts_with("'" + text.toStdString() + "' "), value.error().c_str());
            QVERIFY2(value.error().find("; allowed: auto or ") != std::string::npos, value.error().c_str());
            return;
        }
        QVERIFY2(value, value ? "" : value.error().c_str());
        QCOMPARE(QString::fromStdString(formatCameraFeatureValue(feature, *value)), formatted);
        QCOMPARE(parseCameraFeatureValue(feature, formatCameraFeatureValue(feature, *value)).value(), *value);
    }

    void checksAgainstTheCamerasState()
    {
        FakeCamera camera;
        const auto check = [&](CameraFeature feature, CameraFeatureValue value) {
            return checkCameraFeatureValue(camera.states[static_cast<std::size_t>(feature)], value);
        };
        QVERIFY(check(CameraFeature::Exposure, {}));
        QVERIFY(check(CameraFeature::Exposure, {false, 2047, 0}));
        QCOMPARE(check(CameraFeature::Exposure, {false, 2048, 0}).error(),
                 std::string("exposure 2048 is outside the camera's range 1 to 2047"));
        QCOMPARE(check(CameraFeature::Gain, {}).error(),
                 std::string("gain: this camera has no automatic gain; allowed: 0 to 24 dB"));
        QCOMPARE(check(CameraFeature::Shutter, {false, 1, 0}).error(),
                 std::string("shutter: this camera has no shutter control"));
        QCOMPARE(check(CameraFeature::WhiteBalance, {false, 512, 1024}).error(),
                 std::string("white-balance 512,1024 is outside the camera's range 0 to 1023"));
        camera.states[1].hasManual = false;
        camera.states[1].hasAuto = true;
        QCOMPARE(check(CameraFeature::Gain, {false, 3, 0}).error(),
                 std::string("gain: this camera sets its gain only automatically; allowed: auto"));
    }

    void applyStopsAtTheFirstRefusal()
    {
        FakeCamera camera;
        CameraSettings settings;
        settings.exposure = CameraFeatureValue{false, 100, 0};
        settings.gain = CameraFeatureValue{false, 30, 0}; // outside 0..24
        settings.whiteBalance = CameraFeatureValue{};
        const auto applied = applyCameraSettings(camera, settings);
        QVERIFY(!applied);
        QCOMPARE(applied.error(), std::string("--gain: gain 30 is outside the camera's range 0 to 24 dB"));
        QVERIFY(camera.set.count(CameraFeature::Exposure) == 1);
        QVERIFY(camera.set.count(CameraFeature::WhiteBalance) == 0);

        settings.gain = CameraFeatureValue{false, 12, 0};
        QVERIFY(applyCameraSettings(camera, settings));
        QCOMPARE(camera.set.size(), std::size_t(3));
        QVERIFY(camera.set[CameraFeature::Gain] == (CameraFeatureValue{false, 12, 0}));
    }

    void sourcesWithoutControlsRefuseCameraSettings()
    {
        CameraSettings camera;
        camera.gain = CameraFeatureValue{};
        QVERIFY(checkCameraSettings("v4l2:0", camera));
        QVERIFY(checkCameraSettings("dc1394:00b09d0100a1b2c3", camera));
        QVERIFY(checkCameraSettings("sample", CameraSettings{}));
        const auto refused = checkCameraSettings("replay:/tmp/x", camera);
        QVERIFY(!refused);
        QCOMPARE(refused.error().kind, SourceError::Kind::BadSpec);
        QCOMPARE(refused.error().message,
                 std::string("--gain: replay:/tmp/x has no camera controls (only dc1394 and v4l2 cameras have)"));

        SourceOptions options;
        options.camera = camera;
        const auto sample = openSource("sample", options);
        QVERIFY(!sample);
        QCOMPARE(sample.error().kind, SourceError::Kind::BadSpec);
        QVERIFY2(sample.error().message.starts_with("--gain: sample has no camera controls"),
                 sample.error().message.c_str());
        QVERIFY(openSource("sample", SourceOptions{})); // without camera settings it plays
    }

    void filesHaveNoControls()
    {
        auto sample = openSource("sample", SourceOptions{});
        QVERIFY(sample);
        QVERIFY((*sample)->cameraControls() == nullptr);
        SourceOptions swapped;
        swapped.swapLeftRight = true;
        auto swappedSample = openSource("sample", swapped);
        QVERIFY(swappedSample);
        QVERIFY((*swappedSample)->cameraControls() == nullptr);
    }

    void listingLine()
    {
        QCOMPARE(formatCameraListing({"dc1394:00b09d0100a1b2c3", "00b09d0100a1b2c3", "Bumblebee2 BB2-08S2C",
                                      "Point Grey Research"}),
                 std::string("dc1394:00b09d0100a1b2c3  Bumblebee2 BB2-08S2C (Point Grey Research)"));
        QCOMPARE(formatCameraListing({"v4l2:2", "", "", ""}), std::string("v4l2:2  unknown model (unknown vendor)"));
    }

    // Only the devices OpenCV opens as two images side by side are listed, in device order.
    void v4l2Listing()
    {
        QTemporaryDir sys;
        const QString root = sys.path();
        writeText(root + "/video0/name", "HD Webcam\n");
        writeText(root + "/usb/manufacturer", "Webcam Maker\n");
        writeText(root + "/video1/name", "HD Webcam\n"); // its metadata node: does not open
        writeText(root + "/video10/name", "USB Stereo Camera\n");
        writeText(root + "/usb2/manufacturer", " Stereo Vision Ltd \n");
        QVERIFY(QDir(root).mkpath("usb2/1-1:1.0"));
        QVERIFY(QFile::link(root + "/usb2/1-1:1.0", root + "/video10/device"));
        writeText(root + "/video2/name", "Stereo, no vendor\n");
        writeText(root + "/media0/name", "not a video device\n");
        writeText(root + "/video3/name", "odd width\n");

        std::vector<int> opened;
        const auto open = [&](int index) -> std::optional<V4l2FrameSize> {
            opened.push_back(index);
            switch (index) {
            case 0: return V4l2FrameSize{640, 480};    // one image: not stereo
            case 2: return V4l2FrameSize{1280, 480};
            case 3: return V4l2FrameSize{1281, 480};
            case 10: return V4l2FrameSize{2560, 720};
            default: return std::nullopt;
            }
        };
        const std::vector<CameraListing> cameras = listV4l2Cameras(root.toStdString(), open);
        QCOMPARE(opened, (std::vector<int>{0, 1, 2, 3, 10}));
        QCOMPARE(cameras.size(), std::size_t(2));
        QCOMPARE(formatCameraListing(cameras[0]), std::string("v4l2:2  Stereo, no vendor (unknown vendor)"));
        QCOMPARE(formatCameraListing(cameras[1]), std::string("v4l2:10  USB Stereo Camera (Stereo Vision Ltd)"));
    }

    void noV4l2FolderNoCameras()
    {
        QVERIFY(listV4l2Cameras("/nonexistent/video4linux", [](int) { return V4l2FrameSize{1280, 480}; }).empty());
    }
};

QTEST_APPLESS_MAIN(TestCameraControls)
#include "tst_cameracontrols.moc"
