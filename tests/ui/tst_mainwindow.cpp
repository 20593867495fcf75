// The operator window on the bundled sample: views, suggestion, tuning, shortcuts, bad input.
#include "core/pipeline/Pipeline.h"
#include "ui/CalibrationWizard.h"
#include "ui/MainWindow.h"
#include "ui/SourcePanel.h"
#include "ui/SuggestionWidget.h"
#include "ui/WindowOverlayView.h"

#include <QAction>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QRegularExpression>
#include <QSettings>
#include <QStandardPaths>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace stereoavoid;

class TestMainWindow : public QObject
{
    Q_OBJECT

    QTemporaryDir m_config;

private slots:
    void initTestCase()
    {
        // Keep the user's settings out of it.
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName(QStringLiteral("StereoAvoidTests"));
        QSettings().clear();
    }

    void showsTheSampleAndFollowsTuning()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        sample.framesPerSecond = 0.0;
        QVERIFY(window.openSource(sample));
        QVERIFY(window.calibration().has_value()); // the sample brings its calibration
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 2, 20000);
        QVERIFY(window.suggestionWidget()->isAvailable());

        // Disparity view: the window boundaries are drawn where the windows are.
        auto *view = window.findChild<WindowOverlayView *>(QStringLiteral("disparityView"));
        QVERIFY(view);
        const QImage shot = view->grab().toImage();
        const QTransform t = view->imageToWidget();
        const QPoint boundary = t.map(QPointF(426.0, 300.0)).toPoint(); // center | right at x = 426
        bool lineFound = false;
        for (int dx = -2; dx <= 2 && !lineFound; ++dx) {
            const QColor c = shot.pixelColor(boundary + QPoint(dx, 0));
            lineFound = c.lightness() > 200 || c.saturation() > 150;
        }
        QVERIFY2(lineFound, "no window boundary at x = 426");

        // Selecting the mean method (key 2 is threshold, 1 is mean) makes it the suggestion.
        QTest::keyClick(&window, Qt::Key_1);
        QCOMPARE(window.settings().decision.method == DecisionMethod::Mean, true);
        pipeline.pause();
        QTRY_VERIFY_WITH_TIMEOUT(window.suggestionWidget()->suggestion() == Direction::Left, 5000);

        // A very low T with the blind left window read as blocked, decided again on the paused
        // frame: multi turns around.
        Settings s = window.settings();
        s.decision.method = DecisionMethod::Multi;
        s.decision.threshold = 1.0;
        s.decision.invalid = InvalidPolicy::Obstacle;
        window.applySettings(s);
        QTRY_VERIFY_WITH_TIMEOUT(window.suggestionWidget()->suggestion() == Direction::Rotate, 5000);
        pipeline.stop();
    }

    void aSourceThatCannotOpenIsReportedAndTheOldOneStays()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        QVERIFY(window.openSource(sample));
        SourceChoice camera;
        camera.spec = QStringLiteral("dc1394");
        QVERIFY(!window.openSource(camera)); // no camera here
        auto *state = window.sourcePanel()->findChild<QLabel *>(QStringLiteral("sourceState"));
        QVERIFY(state->text().contains(QLatin1String("no camera found")));
        auto *current = window.sourcePanel()->findChild<QLabel *>(QStringLiteral("currentSource"));
        QVERIFY(current->text().contains(QLatin1String("sample")));
        QVERIFY(!window.loadCalibration(QStringLiteral("/no/calibration.yaml")));
        QVERIFY(state->text().contains(QLatin1String("/no/calibration.yaml")));
        pipeline.stop();
    }

    void shortcutsPauseAndStep()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        SourceChoice folder;
        folder.spec = QStringLiteral("dir:" STEREOAVOID_TEST_DATA "/bumblebee2");
        folder.loop = true;
        folder.framesPerSecond = 20.0;
        QVERIFY(window.openSource(folder));
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        QTest::keyClick(&window, Qt::Key_Space); // pause
        QVERIFY(pipeline.isPaused());
        QTest::qWait(400);
        const long long paused = window.framesShown();
        QTest::qWait(400);
        QCOMPARE(window.framesShown(), paused);
        QTest::keyClick(&window, Qt::Key_Right); // one more frame
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() == paused + 1, 5000);
        QTest::keyClick(&window, Qt::Key_Space); // play again
        QVERIFY(!pipeline.isPaused());
        pipeline.stop();
    }

    // Swapped cameras: the window says so above the views, and the suggestion is stop.
    void aMapThatMakesNoSenseIsSaid()
    {
        QTemporaryDir swapped;
        const QString pairs = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/");
        QVERIFY(QFile::copy(pairs + "wall01_right.jpg", swapped.filePath("wall01_left.jpg")));
        QVERIFY(QFile::copy(pairs + "wall01_left.jpg", swapped.filePath("wall01_right.jpg")));
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        auto *warning = window.findChild<QLabel *>(QStringLiteral("mapWarning"));
        QVERIFY(warning && warning->isHidden());
        SourceChoice folder;
        folder.spec = QStringLiteral("dir:") + swapped.path();
        folder.loop = true;
        folder.framesPerSecond = 0.0;
        QVERIFY(window.openSource(folder));
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 4, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(!warning->isHidden(), 5000);
        QVERIFY2(warning->text().contains(QLatin1String("cameras swapped")), qPrintable(warning->text()));
        QVERIFY(window.suggestionWidget()->suggestion() == Direction::Stop);
        pipeline.stop();
    }

    void theCalibrationWizardTakesRawLivePairs()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        // The chessboard pairs as a live folder, rectified with the sample's calibration: the
        // wizard must get them as captured, not as rectified.
        SourceChoice folder;
        folder.spec = QStringLiteral("dir:" STEREOAVOID_TESTS_DATA "/bumblebee2-chessboard");
        folder.loop = true;
        folder.framesPerSecond = 10.0;
        QVERIFY(window.loadCalibration(QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/stereo.yaml")));
        QVERIFY(window.openSource(folder));
        // The source panel shows what was opened, as if the operator had chosen it there.
        const SourceChoice inPanel = window.sourcePanel()->choice();
        QCOMPARE(inPanel.spec, folder.spec);
        QVERIFY(inPanel.loop);
        QCOMPARE(inPanel.framesPerSecond, 10.0);
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        QTest::keyClick(&window, Qt::Key_Space); // pause, so that the newest frame stays put
        QTRY_VERIFY_WITH_TIMEOUT(pipeline.isIdle(), 10000);
        window.renderNow();

        CalibrationWizard *wizard = window.openCalibrationWizard();
        QVERIFY(wizard->hasLiveSource());
        wizard->setBoard(ChessboardSpec{cv::Size(6, 4), 0.030});
        QVERIFY(wizard->addLivePair());
        QTRY_VERIFY_WITH_TIMEOUT(!wizard->isBusy(), 60000);
        QCOMPARE(wizard->acceptedCount(), 1);
        // The name carries the frame number; that frame's file, read raw, is what was detected.
        const QString name = wizard->findChild<QListWidget *>(QStringLiteral("pairList"))->item(0)->text();
        const QRegularExpressionMatch m = QRegularExpression(QStringLiteral("frame (\\d+)")).match(name);
        QVERIFY2(m.hasMatch(), qPrintable(name));
        const PipelineResult shown = *window.shownResult();
        QCOMPARE(QString::number(shown.frame.report.frame), m.captured(1));
        const cv::Mat file = cv::imread(shown.frame.report.source);
        QVERIFY(!file.empty());
        QCOMPARE(cv::norm(shown.frame.rawLeft, file, cv::NORM_INF), 0.0);
        cv::Mat rawGrey;
        cv::cvtColor(shown.frame.rawLeft, rawGrey, cv::COLOR_BGR2GRAY);
        QCOMPARE(rawGrey.size(), shown.frame.reference.size());
        QVERIFY(cv::norm(rawGrey, shown.frame.reference, cv::NORM_L1) > 0.0); // the rectified one differs
        wizard->close();
        pipeline.stop();
    }

    void layoutAndSettingsAreRestored()
    {
        {
            Pipeline pipeline;
            MainWindow window(pipeline, Settings{});
            window.findChild<QAction *>(QStringLiteral("stackAction"))->trigger(); // the operator's choice
            const bool stacked = window.isStacked();
            QSettings().setValue(QStringLiteral("test/stacked"), stacked);
            Settings s = window.settings();
            s.decision.rate = 0.33;
            window.applySettings(s);
            window.close();
        }
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        QCOMPARE(window.isStacked(), QSettings().value(QStringLiteral("test/stacked")).toBool());
        QVERIFY(QSettings().value(QStringLiteral("session/settings")).toString().contains(QLatin1String("0.33")));
    }

    void fitsA1024x768Screen()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        QVERIFY2(window.minimumSizeHint().width() <= 1024 && window.minimumSizeHint().height() <= 740,
                 qPrintable(QStringLiteral("%1x%2").arg(window.minimumSizeHint().width()).arg(window.minimumSizeHint().height())));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
