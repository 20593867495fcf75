// Settings as versioned JSON: the round trip, and bad files that name the field.
#include "core/settings/SettingsJson.h"

#include <QJsonArray>
#include <QTest>

using namespace stereoavoid;

class TestSettingsJson : public QObject
{
    Q_OBJECT

private slots:
    void roundTrip()
    {
        Settings s;
        s.decision.method = DecisionMethod::Threshold;
        s.decision.threshold = 87.5;
        s.decision.rate = 0.35;
        s.decision.invalid = InvalidPolicy::Obstacle;
        s.decision.band = Band{0.25, 0.9};
        s.matcher = MatcherParameters::defaultsFor(MatcherKind::SemiGlobal);
        s.matcher.blockSize = 7;
        s.matcher.range = SearchRange{16, 128};
        s.matcher.p1 = 100;
        s.matcher.p2 = 900;
        const QJsonObject json = settingsToJson(s);
        QCOMPARE(json["version"].toInt(), 1);
        QCOMPARE(json["parameters"].toObject()["threshold"].toDouble(), 87.5);
        QCOMPARE(json["parameters"].toObject()["band"].toArray(), (QJsonArray{0.25, 0.9}));

        const auto back = settingsFromJson(json);
        QVERIFY2(back, back ? "" : back.error().c_str());
        QVERIFY(back->decision == s.decision);
        QVERIFY(back->matcher == s.matcher);
    }

    // The mount has no default: unset, a profile leaves it out, so loading it keeps it unset.
    void theMountIsWrittenOnlyWhenGiven()
    {
        Settings s;
        s.decision.ground.mode = GroundMode::Fit;
        s.decision.ground.tolerancePx = 2.5;
        QJsonObject json = settingsToJson(s);
        QJsonObject parameters = json["parameters"].toObject();
        QCOMPARE(parameters["ground"].toString(), QStringLiteral("fit"));
        QVERIFY(!parameters.contains("camera-height") && !parameters.contains("camera-pitch"));
        auto back = settingsFromJson(json);
        QVERIFY(back);
        QVERIFY(back->decision == s.decision);
        QVERIFY(!back->decision.ground.heightM);

        s.decision.ground.heightM = 0.42;
        s.decision.ground.pitchDeg = -3.5;
        json = settingsToJson(s);
        QCOMPARE(json["parameters"].toObject()["camera-height"].toDouble(), 0.42);
        back = settingsFromJson(json);
        QVERIFY(back);
        QVERIFY(back->decision.ground == s.decision.ground);
        // Out of range in a profile: named.
        parameters = json["parameters"].toObject();
        parameters["camera-pitch"] = 120;
        json["parameters"] = parameters;
        back = settingsFromJson(json);
        QVERIFY(!back);
        QVERIFY2(back.error().find("camera-pitch") != std::string::npos, back.error().c_str());
    }

    void absentFieldsKeepTheBase()
    {
        Settings base;
        base.decision.rate = 0.4;
        const QJsonObject json{{"format", "stereoavoid-settings"}, {"version", 1},
                               {"parameters", QJsonObject{{"threshold", 60}}}};
        const auto s = settingsFromJson(json, base);
        QVERIFY(s);
        QCOMPARE(s->decision.threshold, 60.0);
        QCOMPARE(s->decision.rate, 0.4);
    }

    // A profile at a downscale: the factor is applied first (it rescales the defaults), then the
    // T and range it holds, which are in processed pixels; the factor may be written as a number.
    void downscaleBeforeItsPixelValues()
    {
        const QJsonObject json{{"format", "stereoavoid-settings"}, {"version", 1},
                               {"parameters", QJsonObject{{"threshold", 50}, {"downscale", 2}}}};
        const auto s = settingsFromJson(json);
        QVERIFY2(s, s ? "" : s.error().c_str());
        QCOMPARE(s->downscale, 2);
        QCOMPARE(s->decision.threshold, 50.0);
        QCOMPARE(s->matcher.range.numDisparities, 128);
        const auto back = settingsFromJson(settingsToJson(*s));
        QVERIFY(back);
        QCOMPARE(back->downscale, 2);
        QCOMPARE(back->decision.threshold, 50.0);
        QCOMPARE(back->matcher.range.numDisparities, 128);
    }

    void badFiles_data()
    {
        QTest::addColumn<QJsonObject>("json");
        QTest::addColumn<QString>("message");
        const auto with = [](QJsonObject parameters) {
            return QJsonObject{{"format", "stereoavoid-settings"}, {"version", 1}, {"parameters", parameters}};
        };
        QTest::newRow("not a settings file") << QJsonObject{{"x", 1}} << "field 'format'";
        QTest::newRow("a future version") << QJsonObject{{"format", "stereoavoid-settings"}, {"version", 7},
                                                         {"parameters", QJsonObject{}}}
                                          << "field 'version': expected 1, found 7";
        QTest::newRow("threshold out of range") << with({{"threshold", 5000}})
                                                << "field 'threshold': 5000 is out of range; allowed: a number from 0 to 1024";
        QTest::newRow("threshold as text") << with({{"threshold", "near"}}) << "field 'threshold': is not a number";
        QTest::newRow("unknown method") << with({{"method", "vote"}}) << "field 'method': 'vote' is not a valid choice";
        QTest::newRow("band upside down") << with({{"band", QJsonArray{0.9, 0.1}}}) << "field 'band'";
        QTest::newRow("unknown field") << with({{"speed", 3}}) << "field 'speed': not a StereoAvoid parameter";
        QTest::newRow("P2 not above P1") << with({{"matcher", "sgbm"}, {"p1", 500}, {"p2", 100}}) << "--p2: 100 must be greater";
    }

    void badFiles()
    {
        QFETCH(QJsonObject, json);
        QFETCH(QString, message);
        const auto s = settingsFromJson(json);
        QVERIFY(!s);
        QVERIFY2(QString::fromStdString(s.error()).contains(message), s.error().c_str());
    }
};

QTEST_APPLESS_MAIN(TestSettingsJson)
#include "tst_settingsjson.moc"
