// Settings that cannot work are refused with a message (SPEC 4a, last point).
#include "core/settings/SettingsCheck.h"

#include <QTest>

using namespace stereoavoid;

class TestSettingsCheck : public QObject
{
    Q_OBJECT

private slots:
    void defaultsWork() { QVERIFY(checkReachable(Settings{}, 480)); }

    // SPEC 4b: model and fit need the mount (given, or the source's) and a calibration.
    void groundNeedsItsMountAndCalibration()
    {
        Settings s;
        QVERIFY(checkGround(s, false, std::nullopt)); // off needs nothing
        s.decision.ground.mode = GroundMode::Model;
        const auto noHeight = checkGround(s, true, std::nullopt);
        QVERIFY(!noHeight);
        QVERIFY2(noHeight.error().find("--camera-height") != std::string::npos, noHeight.error().c_str());
        s.decision.ground.heightM = 0.4;
        const auto noPitch = checkGround(s, true, std::nullopt);
        QVERIFY(!noPitch);
        QVERIFY2(noPitch.error().find("--camera-pitch") != std::string::npos, noPitch.error().c_str());
        s.decision.ground.pitchDeg = 10.0;
        QVERIFY(checkGround(s, true, std::nullopt));
        const auto uncalibrated = checkGround(s, false, std::nullopt);
        QVERIFY(!uncalibrated);
        QVERIFY2(uncalibrated.error().find("--calibration") != std::string::npos, uncalibrated.error().c_str());
        // A simulated source knows its mount: nothing needs to be given.
        Settings fit;
        fit.decision.ground.mode = GroundMode::Fit;
        QVERIFY(checkGround(fit, true, CameraMount{0.3, 25.0}));
        // Each part given overrides the source's.
        fit.decision.ground.pitchDeg = 20.0;
        QVERIFY(resolveMount(fit.decision.ground, CameraMount{0.3, 25.0}) == (CameraMount{0.3, 20.0}));
        QVERIFY(!resolveMount(fit.decision.ground, std::nullopt));
    }

    void unreachableThreshold_data()
    {
        QTest::addColumn<double>("threshold");
        QTest::addColumn<int>("numDisparities");
        QTest::addColumn<bool>("refused");
        QTest::newRow("paper: T 120 with 256 disparities") << 120.0 << 256 << false;
        QTest::newRow("T just below the largest disparity") << 254.5 << 256 << false;
        QTest::newRow("T equal to the largest disparity: nothing is ever above it") << 255.0 << 256 << true;
        QTest::newRow("T 120 with 64 disparities (0..63)") << 120.0 << 64 << true;
    }

    void unreachableThreshold()
    {
        QFETCH(double, threshold);
        QFETCH(int, numDisparities);
        QFETCH(bool, refused);
        Settings s;
        s.decision.threshold = threshold;
        s.matcher.range.numDisparities = numDisparities;
        const auto checked = checkReachable(s, 0);
        QCOMPARE(!checked, refused);
        if (refused) {
            const QString message = QString::fromStdString(checked.error());
            const QString largest = QString::number(numDisparities - 1);
            QVERIFY2(message.startsWith(QLatin1String("--threshold: ")), qPrintable(message));
            QVERIFY2(message.contains(QStringLiteral("search range is 0..%1 px").arg(largest)), qPrintable(message));
            QVERIFY2(message.contains(QStringLiteral("--num-disparities %1").arg(numDisparities)), qPrintable(message));
            QVERIFY2(message.contains(QStringLiteral("T must be below %1 px").arg(largest)), qPrintable(message));
        }
    }

    void emptyBand()
    {
        Settings s;
        s.decision.band = Band{0.5, 0.501};
        QVERIFY(checkReachable(s, 0)); // height unknown: only T is checked
        QVERIFY(checkReachable(s, 2000)); // row 1000 at 2000 rows
        const auto refused = checkReachable(s, 480);
        QVERIFY(!refused);
        const QString message = QString::fromStdString(refused.error());
        QVERIFY2(message.startsWith(QLatin1String("--band: 0.5,0.501 holds no row of the 480-row")), qPrintable(message));
    }

    void profileKeysNameTheProfile()
    {
        Settings s;
        s.decision.threshold = 300.0;
        const auto refused = checkReachable(s, 480, [](std::string_view key) {
            return "profile field.json, key \"" + std::string(key) + "\"";
        });
        QVERIFY(!refused);
        QVERIFY2(refused.error().starts_with("profile field.json, key \"threshold\": "), refused.error().c_str());
    }
};

QTEST_APPLESS_MAIN(TestSettingsCheck)
#include "tst_settingscheck.moc"
