// The operator window on the bundled sample: the suggestion and every method follow tuning.
#include "core/BundledSample.h"
#include "ui/MainWindow.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QTest>

using namespace stereoavoid;

class TestMainWindow : public QObject
{
    Q_OBJECT

private slots:
    void followsTheThreshold()
    {
        const auto sample = BundledSample::disparityMap();
        QVERIFY(sample);
        MainWindow window{Settings{}};
        window.setDisparity(*sample, BundledSample::kDisparityName);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));

        auto *suggestion = window.findChild<QLabel *>(QStringLiteral("suggestion"));
        QVERIFY(suggestion);
        QVERIFY2(suggestion->text().contains(QLatin1String("FORWARD")), qPrintable(suggestion->text()));

        // T = 20 px on Teddy: most of every window is nearer, so multi turns around.
        auto spins = window.findChildren<QDoubleSpinBox *>();
        QDoubleSpinBox *threshold = nullptr;
        for (QDoubleSpinBox *spin : spins)
            if (spin->suffix().contains(QLatin1String("px")))
                threshold = spin;
        QVERIFY(threshold);
        threshold->setValue(20.0);
        QCOMPARE(window.settings().decision.threshold, 20.0);
        QVERIFY2(suggestion->text().contains(QLatin1String("TURN AROUND")), qPrintable(suggestion->text()));

        threshold->setValue(5000.0); // clamped to the table's range
        QCOMPARE(threshold->value(), 1024.0);
    }

    void showsAnErrorAndKeepsRunning()
    {
        MainWindow window{Settings{}};
        window.showError(QStringLiteral("/data/map.png: no such file"));
        auto *suggestion = window.findChild<QLabel *>(QStringLiteral("suggestion"));
        QVERIFY(suggestion->text().contains(QLatin1String("no such file")));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
