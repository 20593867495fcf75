// The source panel's camera picker: it lists what --list-cameras lists, searching off the
// window's thread, and picking a camera fills in the source to open.
#include "ui/SourcePanel.h"

#include <QComboBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include <atomic>
#include <thread>

using namespace stereoavoid;

namespace {

CameraSearch twoCameras()
{
    CameraSearch search;
    search.cameras.push_back({"dc1394:00b09d0100a1b2c3", "00b09d0100a1b2c3", "Bumblebee2 BB2-08S2C", "Point Grey Research"});
    search.cameras.push_back({"v4l2:2", "", "ZED", "Stereolabs"});
    return search;
}

void chooseKind(SourcePanel &panel, const QString &startsWith)
{
    auto *kind = panel.findChild<QComboBox *>(QStringLiteral("sourceKind"));
    for (int i = 0; i < kind->count(); ++i) {
        if (kind->itemText(i).startsWith(startsWith)) {
            kind->setCurrentIndex(i);
            return;
        }
    }
    QFAIL("no such source kind");
}

} // namespace

class TestSourcePanel : public QObject
{
    Q_OBJECT

private slots:
    void choosingACameraKindSearchesOffTheWindowThread()
    {
        SourcePanel panel;
        std::atomic<bool> onOtherThread{false};
        const std::thread::id windowThread = std::this_thread::get_id();
        panel.setCameraFinder([&] {
            onOtherThread = std::this_thread::get_id() != windowThread;
            return twoCameras();
        });
        QSignalSpy finished(&panel, &SourcePanel::cameraSearchFinished);
        chooseKind(panel, QStringLiteral("Bumblebee2"));
        QVERIFY(panel.isSearchingCameras());
        QVERIFY(finished.wait(5000));
        QVERIFY(onOtherThread.load());
        auto *picker = panel.findChild<QComboBox *>(QStringLiteral("cameraPicker"));
        QCOMPARE(picker->count(), 3); // a prompt, then the two cameras
        QCOMPARE(picker->itemText(1), QString::fromStdString(formatCameraListing(twoCameras().cameras[0])));
        QVERIFY(picker->isEnabled());
    }

    void pickingACameraFillsTheSource_data()
    {
        QTest::addColumn<int>("row");
        QTest::addColumn<QString>("spec");
        QTest::newRow("the Bumblebee2 on IEEE-1394") << 1 << QStringLiteral("dc1394:00b09d0100a1b2c3");
        QTest::newRow("a USB stereo camera: the kind follows the camera") << 2 << QStringLiteral("v4l2:2");
    }

    void pickingACameraFillsTheSource()
    {
        QFETCH(int, row);
        QFETCH(QString, spec);
        SourcePanel panel;
        panel.setCameraFinder(&twoCameras);
        QSignalSpy finished(&panel, &SourcePanel::cameraSearchFinished);
        chooseKind(panel, QStringLiteral("Bumblebee2"));
        QVERIFY(finished.wait(5000));
        auto *picker = panel.findChild<QComboBox *>(QStringLiteral("cameraPicker"));
        picker->setCurrentIndex(row);
        emit picker->activated(row);
        QCOMPARE(panel.choice().spec, spec);
    }

    void noCameraSaysSoWithTheBusProblem()
    {
        SourcePanel panel;
        panel.setCameraFinder([] {
            CameraSearch search;
            search.problems.push_back("dc1394: libdc1394 could not start (no IEEE-1394 controller)");
            return search;
        });
        QSignalSpy finished(&panel, &SourcePanel::cameraSearchFinished);
        chooseKind(panel, QStringLiteral("USB"));
        QVERIFY(finished.wait(5000));
        auto *picker = panel.findChild<QComboBox *>(QStringLiteral("cameraPicker"));
        QCOMPARE(picker->count(), 1);
        QVERIFY(picker->itemText(0).startsWith(QStringLiteral("no camera found")));
        QVERIFY(picker->itemText(0).contains(QStringLiteral("no IEEE-1394 controller")));
        // Picking the "none" line changes nothing.
        const QString before = panel.choice().spec;
        emit picker->activated(0);
        QCOMPARE(panel.choice().spec, before);
    }

    void findSearchesAgain()
    {
        SourcePanel panel;
        int searches = 0;
        panel.setCameraFinder([&] {
            ++searches;
            return searches == 1 ? CameraSearch{} : twoCameras();
        });
        QSignalSpy finished(&panel, &SourcePanel::cameraSearchFinished);
        chooseKind(panel, QStringLiteral("Bumblebee2"));
        QVERIFY(finished.wait(5000));
        auto *picker = panel.findChild<QComboBox *>(QStringLiteral("cameraPicker"));
        QCOMPARE(picker->count(), 1);
        // Changing kind again does not search again by itself; Find does (a camera plugged in).
        chooseKind(panel, QStringLiteral("USB"));
        QVERIFY(!panel.isSearchingCameras());
        panel.findChild<QPushButton *>(QStringLiteral("findCameras"))->click();
        QVERIFY(finished.wait(5000));
        QCOMPARE(searches, 2);
        QCOMPARE(picker->count(), 3);
    }

    void theSampleNeedsNoSearch()
    {
        SourcePanel panel;
        bool searched = false;
        panel.setCameraFinder([&] {
            searched = true;
            return CameraSearch{};
        });
        chooseKind(panel, QStringLiteral("Folder"));
        QTest::qWait(50);
        QVERIFY(!searched);
        QVERIFY(!panel.findChild<QComboBox *>(QStringLiteral("cameraPicker"))->isEnabled());
    }
};

QTEST_MAIN(TestSourcePanel)
#include "tst_sourcepanel.moc"
