// The parameter table: names, defaults, parsing and range checks with messages that say what is allowed.
#include "core/settings/ParameterTable.h"

#include <QSet>
#include <QTest>

using namespace stereoavoid;

class TestParameterTable : public QObject
{
    Q_OBJECT

private slots:
    void keysAreUniqueAndDocumented()
    {
        QSet<QString> keys;
        for (const ParameterSpec &spec : parameterTable()) {
            const QString key = QString::fromLatin1(spec.key.data(), qsizetype(spec.key.size()));
            QVERIFY2(!keys.contains(key), qPrintable(key));
            keys.insert(key);
            QVERIFY(!spec.label.empty());
            QVERIFY(!spec.help.empty());
            QVERIFY(spec.read && spec.write);
        }
        for (const char *required : {"method", "threshold", "rate", "invalid", "band", "disparity-scale",
                                     "disparity-invalid", "min-disparity", "num-disparities"})
            QVERIFY2(keys.contains(QLatin1String(required)), required);
    }

    void defaultsAreThePapers()
    {
        const Settings s;
        QVERIFY(s.decision.method == DecisionMethod::Multi);
        QCOMPARE(s.decision.threshold, 120.0);
        QCOMPARE(s.decision.rate, 0.2);
        QVERIFY(s.decision.invalid == InvalidPolicy::Zero);
        QCOMPARE(s.matcher.range.maxDisparity(), 255);
        QCOMPARE(s.decisionParameters().maxDisparity, 255.0);
        QCOMPARE(findParameter("band")->format(findParameter("band")->read(s)), std::string("0,1"));
    }

    void accepted_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("text");
        QTest::newRow("threshold 40") << "threshold" << "40";
        QTest::newRow("threshold 0 (lower bound)") << "threshold" << "0";
        QTest::newRow("rate 1 (upper bound)") << "rate" << "1";
        QTest::newRow("method mean") << "method" << "mean";
        QTest::newRow("invalid exclude") << "invalid" << "exclude";
        QTest::newRow("band lower half") << "band" << "0.5,1";
        QTest::newRow("num-disparities 128") << "num-disparities" << "128";
        QTest::newRow("min-disparity -16") << "min-disparity" << "-16";
        QTest::newRow("disparity-scale 256") << "disparity-scale" << "256";
        QTest::newRow("disparity-invalid 65535") << "disparity-invalid" << "65535";
        QTest::newRow("downscale 4") << "downscale" << "4";
    }

    void accepted()
    {
        QFETCH(QString, key);
        QFETCH(QString, text);
        Settings s;
        const auto result = applyParameter(s, key.toStdString(), text.toStdString());
        QVERIFY2(result, result ? "" : result.error().c_str());
        const ParameterSpec *spec = findParameter(key.toStdString());
        QCOMPARE(QString::fromStdString(spec->format(spec->read(s))), text);
    }

    void rejected_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("message");
        QTest::newRow("rate above 1") << "rate" << "1.5" << "1.5 is out of range; allowed: a number from 0 to 1";
        QTest::newRow("negative threshold") << "threshold" << "-1" << "allowed: a number from 0 to 1024";
        QTest::newRow("threshold not a number") << "threshold" << "far" << "'far' is not a number";
        QTest::newRow("threshold with a unit") << "threshold" << "120px" << "'120px' is not a number";
        QTest::newRow("threshold nan") << "threshold" << "nan" << "is not a number";
        QTest::newRow("unknown method") << "method" << "median" << "allowed: mean, threshold or multi";
        QTest::newRow("band upside down") << "band" << "0.8,0.2" << "allowed: TOP,BOTTOM with 0 <= TOP < BOTTOM <= 1";
        QTest::newRow("band beyond the image") << "band" << "0.5,1.2" << "out of range";
        QTest::newRow("band with one number") << "band" << "0.5" << "is not a pair";
        QTest::newRow("num-disparities not a multiple of 16") << "num-disparities" << "100" << "not a multiple of 16";
        QTest::newRow("num-disparities fractional") << "num-disparities" << "16.5" << "not a whole number";
        QTest::newRow("zero scale") << "disparity-scale" << "0" << "greater than 0";
        QTest::newRow("downscale by 3") << "downscale" << "3" << "'3' is not a valid choice; allowed: 1, 2 or 4";
        QTest::newRow("downscale by 0") << "downscale" << "0" << "allowed: 1, 2 or 4";
        QTest::newRow("downscale by a half") << "downscale" << "0.5" << "allowed: 1, 2 or 4";
    }

    // A downscale factor rescales T and the search range with the image; the range is rounded up
    // to a multiple of 16, never nearer than before, and the way back restores them.
    void downscaleRescalesTAndTheRange_data()
    {
        QTest::addColumn<int>("factor");
        QTest::addColumn<double>("threshold");
        QTest::addColumn<int>("numDisparities");
        QTest::newRow("full size: the paper's") << 1 << 120.0 << 256;
        QTest::newRow("1/2: 60 px, 128 disparities") << 2 << 60.0 << 128;
        QTest::newRow("1/4: 30 px, 64 disparities") << 4 << 30.0 << 64;
    }

    void downscaleRescalesTAndTheRange()
    {
        QFETCH(int, factor);
        QFETCH(double, threshold);
        QFETCH(int, numDisparities);
        Settings s;
        QVERIFY(applyParameter(s, "downscale", std::to_string(factor)));
        QCOMPARE(s.downscale, factor);
        QCOMPARE(s.decision.threshold, threshold);
        QCOMPARE(s.matcher.range.numDisparities, numDisparities);
        QVERIFY(applyParameter(s, "downscale", "1"));
        QCOMPARE(s.decision.threshold, 120.0);
        QCOMPARE(s.matcher.range.numDisparities, 256);

        // 96 disparities (0..95 px) at full size reach 47.5 px at 1/2: 48 would do, 16-rounded is 48;
        // at 1/4, 24 rounds up to 32 (never fewer than the depths searched before).
        Settings narrow;
        narrow.matcher.range.numDisparities = 96;
        QVERIFY(applyParameter(narrow, "downscale", std::to_string(factor)));
        QVERIFY(narrow.matcher.range.numDisparities % 16 == 0);
        QVERIFY(narrow.matcher.range.numDisparities * factor >= 96);
    }

    void rejected()
    {
        QFETCH(QString, key);
        QFETCH(QString, text);
        QFETCH(QString, message);
        Settings s;
        const Settings before = s;
        const auto result = applyParameter(s, key.toStdString(), text.toStdString());
        QVERIFY(!result);
        QVERIFY2(QString::fromStdString(result.error()).contains(message), result.error().c_str());
        QVERIFY(s.decision == before.decision); // nothing changes on error
        QVERIFY(s.matcher == before.matcher);
        QCOMPARE(s.disparityEncoding.scale, before.disparityEncoding.scale);
    }

    void unknownKey()
    {
        Settings s;
        const auto result = applyParameter(s, "speed", "3");
        QVERIFY(!result);
        QVERIFY(QString::fromStdString(result.error()).contains(QLatin1String("unknown parameter 'speed'")));
    }
};

QTEST_APPLESS_MAIN(TestParameterTable)
#include "tst_parametertable.moc"
