// The JSON object of one frame (SPEC section 5).
#include "core/io/FrameReport.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QTest>

#include <limits>

using namespace stereoavoid;

class TestFrameReport : public QObject
{
    Q_OBJECT

private slots:
    void fieldsOfTheSpec()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(10, 640, 130.0f);
        map.pixels.colRange(0, 213).setTo(std::numeric_limits<float>::quiet_NaN());
        map.blindColumns = 256;
        FrameReport report;
        report.frame = 7;
        report.source = "chair01";
        report.parameters.invalid = InvalidPolicy::Exclude;
        report.decision = evaluate(map, report.parameters);
        report.timingsMs = {{"decide", 0.02}};

        // Through text, as a consumer of the headless output sees it.
        const QJsonObject o = QJsonDocument::fromJson(QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact)).object();
        QCOMPARE(o["frame"].toInt(), 7);
        QCOMPARE(o["width"].toInt(), 640);
        QCOMPARE(o["height"].toInt(), 10);
        QCOMPARE(o["method"].toString(), QStringLiteral("multi"));
        QCOMPARE(o["threshold"].toDouble(), 120.0);
        QCOMPARE(o["rate"].toDouble(), 0.2);
        QCOMPARE(o["invalid"].toString(), QStringLiteral("exclude"));
        QCOMPARE(o["band"].toArray(), (QJsonArray{0, 10}));
        QCOMPARE(o["source"].toString(), QStringLiteral("chair01"));
        QCOMPARE(o["timing_ms"].toObject()["decide"].toDouble(), 0.02);

        const QJsonArray windows = o["windows"].toArray();
        QCOMPARE(windows.size(), 3);
        const QJsonObject left = windows[0].toObject();
        QCOMPARE(left["name"].toString(), QStringLiteral("left"));
        QCOMPARE(left["x"].toInt(), 0);
        QCOMPARE(left["width"].toInt(), 213);
        QCOMPARE(left["pixels"].toInt(), 2130);
        QCOMPARE(left["valid"].toInt(), 0);
        QVERIFY(left["mean"].isNull()); // +infinity under exclude: nothing known
        QCOMPARE(left["fraction"].toDouble(), 1.0);
        QCOMPARE(left["blind"].toInt(), 2130);
        QCOMPARE(left["known"].toDouble(), 0.0);
        QCOMPARE(left["unknown"].toBool(), true);
        QCOMPARE(o["min_known"].toDouble(), 0.25);
        const QJsonObject center = windows[1].toObject();
        QCOMPARE(center["name"].toString(), QStringLiteral("center"));
        QCOMPARE(center["mean"].toDouble(), 130.0);
        QCOMPARE(center["above"].toInt(), 10 * (426 - 256)); // the blind columns count as invalid
        QCOMPARE(center["valid"].toInt(), 10 * (426 - 256));
        QCOMPARE(center["blind"].toInt(), 10 * (256 - 213));
        QCOMPARE(center["known"].toDouble(), 1.0 - 43.0 / 213.0);
        QCOMPARE(center["unknown"].toBool(), false);
        QCOMPARE(windows[2].toObject()["name"].toString(), QStringLiteral("right"));

        const QJsonObject decisions = o["decisions"].toObject();
        QCOMPARE(decisions["mean"].toString(), QStringLiteral("forward")); // center and right tie at 130
        QCOMPARE(decisions["threshold"].toString(), QStringLiteral("right")); // left is unknown
        QCOMPARE(decisions["multi"].toString(), QStringLiteral("rotate"));
        QCOMPARE(o["decision"].toString(), QStringLiteral("rotate"));
    }

    // SPEC 3: `above` is A under every policy, so fraction = above / denominator holds in JSON.
    void aboveIsTheCountOfThePolicy_data()
    {
        QTest::addColumn<int>("policy");
        QTest::addColumn<int>("above");
        QTest::addColumn<int>("denominator");
        // A center window of 3 x 10 pixels: 20 valid at 130 (above T), 10 invalid.
        QTest::newRow("zero: valid pixels above T, of N") << int(InvalidPolicy::Zero) << 20 << 30;
        QTest::newRow("exclude: valid pixels above T, of V") << int(InvalidPolicy::Exclude) << 20 << 20;
        QTest::newRow("obstacle: with the invalid ones, of N") << int(InvalidPolicy::Obstacle) << 30 << 30;
    }

    void aboveIsTheCountOfThePolicy()
    {
        QFETCH(int, policy);
        QFETCH(int, above);
        QFETCH(int, denominator);
        DisparityMap map;
        map.pixels = cv::Mat1f(10, 9, 130.0f);
        map.pixels.rowRange(0, 10).colRange(3, 4).setTo(std::numeric_limits<float>::quiet_NaN());
        FrameReport report;
        report.parameters.invalid = static_cast<InvalidPolicy>(policy);
        report.parameters.fill.mode = FillMode::Off; // the policy's own count of the invalid column
        report.decision = evaluate(map, report.parameters);
        const QJsonObject center = toJson(report)["windows"].toArray()[1].toObject();
        QCOMPARE(center["above"].toInt(), above);
        QCOMPARE(center["fraction"].toDouble(), double(above) / denominator);
    }

    void meansKeepTheirDigits()
    {
        DisparityMap map;
        map.pixels = cv::Mat1f(3, 3, 1.0f);
        map.pixels(0, 1) = 2.0f; // center mean 4/3
        FrameReport report;
        report.decision = evaluate(map, report.parameters);
        const QByteArray text = QJsonDocument(toJson(report)).toJson(QJsonDocument::Compact);
        QVERIFY2(text.contains("\"mean\":1.3333333"), text.constData());
    }
};

QTEST_MAIN(TestFrameReport)
#include "tst_framereport.moc"
