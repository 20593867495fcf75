// The dc1394 camera list (--list-cameras, the window's camera picker) and how the driver picks
// a camera from it, on a simulated bus and on this machine's real one; and the GUID text.
#include "FakeDc1394Bus.h"

#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/Dc1394CameraList.h"

#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;
using namespace stereoavoid::testing;

class TestDc1394CameraList : public QObject
{
    Q_OBJECT

    QTemporaryDir m_cache; // where opened cameras save their factory calibration

private slots:
    void initTestCase()
    {
        QVERIFY(m_cache.isValid());
        qputenv("XDG_CACHE_HOME", m_cache.path().toLocal8Bit());
    }

    // Every camera, Bumblebee2 or not, with the spec --source takes.
    void cameraList_data()
    {
        QTest::addColumn<QString>("enumerateError");
        QTest::addColumn<QStringList>("models");
        QTest::addColumn<QStringList>("specs");
        QTest::newRow("a Bumblebee2 and a Dragonfly2: both listed")
            << QString() << QStringList{"Bumblebee2 BB2-08S2C", "Dragonfly2 DR2-HIBW"}
            << QStringList{"dc1394:00b09d0100a1b2c3", "dc1394:0000000000a1b2c3"};
        QTest::newRow("empty bus: an empty list, not an error") << QString() << QStringList() << QStringList();
        QTest::newRow("libdc1394 cannot look: the error") << "enumerating cameras failed" << QStringList() << QStringList();
    }

    void cameraList()
    {
        QFETCH(QString, enumerateError);
        QFETCH(QStringList, models);
        QFETCH(QStringList, specs);
        FakeDc1394Bus bus;
        bus.enumerateError = enumerateError.toStdString();
        const std::uint64_t guids[] = {kGuid, 0xa1b2c3};
        for (qsizetype i = 0; i < models.size(); ++i)
            bus.cameras.push_back({guids[i], 0, "Point Grey Research", models[i].toStdString()});

        const auto listed = listDc1394Cameras(bus);
        if (!enumerateError.isEmpty()) {
            QVERIFY(!listed);
            QVERIFY2(contains(listed.error(), "enumerating cameras failed"), listed.error().c_str());
            return;
        }
        QVERIFY2(listed, listed ? "" : listed.error().c_str());
        QCOMPARE(qsizetype(listed->size()), specs.size());
        for (qsizetype i = 0; i < specs.size(); ++i) {
            const CameraListing &camera = (*listed)[std::size_t(i)];
            QCOMPARE(QString::fromStdString(camera.spec), specs[i]);
            QCOMPARE(camera.guid.size(), std::size_t(16)); // always 16 hex digits
            QCOMPARE("dc1394:" + camera.guid, camera.spec);
            QCOMPARE(Bumblebee2Camera::parseGuid(camera.guid), std::optional<std::uint64_t>(guids[i]));
            QCOMPARE(QString::fromStdString(camera.model), models[i]);
            QCOMPARE(camera.vendor, std::string("Point Grey Research"));
        }
    }

    // This machine has no IEEE-1394 controller: libdc1394 finds no camera, which is a list.
    void cameraListOnRealBus()
    {
        const auto listed = listDc1394Cameras();
        QVERIFY2(listed, listed ? "" : listed.error().c_str());
        if (!listed->empty())
            QSKIP("an IEEE-1394 camera is attached");
        QVERIFY(listed->empty());
    }

    void guidText_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<bool>("valid");
        QTest::addColumn<quint64>("guid");
        QTest::newRow("16 hex digits") << "00b09d0100a1b2c3" << true << quint64(kGuid);
        QTest::newRow("0x prefix, capitals") << "0x00B09D0100A1B2C3" << true << quint64(kGuid);
        QTest::newRow("short form") << "a1b2c3" << true << quint64(0xa1b2c3);
        QTest::newRow("17 digits") << "100b09d0100a1b2c3" << false << quint64(0);
        QTest::newRow("not hex") << "00b09d0100a1b2cz" << false << quint64(0);
        QTest::newRow("empty") << "" << false << quint64(0);
    }

    void guidText()
    {
        QFETCH(QString, text);
        QFETCH(bool, valid);
        QFETCH(quint64, guid);
        const auto parsed = Bumblebee2Camera::parseGuid(text.toStdString());
        QCOMPARE(parsed.has_value(), valid);
        if (valid) {
            QCOMPARE(quint64(*parsed), guid);
            QCOMPARE(Bumblebee2Camera::parseGuid(Bumblebee2Camera::formatGuid(*parsed)), parsed);
        }
    }

    void chooseCamera_data()
    {
        QTest::addColumn<QStringList>("models");
        QTest::addColumn<QString>("guid");
        QTest::addColumn<bool>("opens");
        QTest::addColumn<quint64>("chosen");
        QTest::addColumn<QStringList>("messageWords");
        const QStringList two = {"Bumblebee2 BB2-08S2C", "Bumblebee2 BB2-03S2M"};
        QTest::newRow("one Bumblebee2, no GUID: taken") << QStringList{"Bumblebee2 BB2-08S2C"} << QString() << true
                                                        << quint64(kGuid) << QStringList();
        QTest::newRow("a Bumblebee2 beside another camera: the Bumblebee2")
            << QStringList{"Dragonfly2 DR2-HIBW", "BB2-03S2C"} << QString() << true << quint64(kOtherGuid) << QStringList();
        QTest::newRow("two Bumblebee2, no GUID: refused, both listed")
            << two << QString() << false << quint64(0)
            << QStringList{"no GUID", "00b09d0100a1b2c3", "Bumblebee2 BB2-08S2C", "00b09d0100d4e5f6", "Bumblebee2 BB2-03S2M"};
        QTest::newRow("two Bumblebee2, GUID of the second") << two << "00b09d0100d4e5f6" << true << quint64(kOtherGuid) << QStringList();
        QTest::newRow("GUID not on the bus: refused, what is there listed")
            << two << "0123456789abcdef" << false << quint64(0)
            << QStringList{"0123456789abcdef", "00b09d0100a1b2c3", "00b09d0100d4e5f6"};
        QTest::newRow("no Bumblebee2 at all: refused, listed")
            << QStringList{"Dragonfly2 DR2-HIBW", "Flea2 FL2-08S2C"} << QString() << false << quint64(0)
            << QStringList{"no Bumblebee2", "Dragonfly2 DR2-HIBW", "Flea2 FL2-08S2C"};
    }

    void chooseCamera()
    {
        QFETCH(QStringList, models);
        QFETCH(QString, guid);
        QFETCH(bool, opens);
        QFETCH(quint64, chosen);
        QFETCH(QStringList, messageWords);
        auto bus = bumblebeeBus();
        bus->cameras.clear();
        const std::uint64_t guids[] = {kGuid, kOtherGuid};
        for (qsizetype i = 0; i < models.size(); ++i)
            bus->cameras.push_back({guids[i], 0, "Point Grey Research", models[i].toStdString()});
        Bumblebee2Options options = optionsFor(bus);
        if (!guid.isEmpty())
            options.guid = Bumblebee2Camera::parseGuid(guid.toStdString());
        Bumblebee2Camera camera(options);
        const auto opened = camera.open();
        QCOMPARE(bool(opened), opens);
        if (opens) {
            QCOMPARE(quint64(bus->openGuid()), chosen);
            QCOMPARE(quint64(camera.guid()), chosen);
        } else {
            for (const QString &word : messageWords)
                QVERIFY2(contains(opened.error(), word.toUtf8().constData()), opened.error().c_str());
            QCOMPARE(quint64(bus->openGuid()), quint64(0));
        }
    }
};

QTEST_APPLESS_MAIN(TestDc1394CameraList)
#include "tst_dc1394cameralist.moc"
