// The operator window on the bundled sample: views, suggestion, tuning, shortcuts, bad input;
// the operator's STOP (always in sight, Escape wherever the focus is, a deliberate release), plain
// keys that stay in the field that has the focus, the two views at one scale, and a layout that
// clips nothing at 1280x800 and 1920x1080.
#include "core/capture/SourceFactory.h"
#include "core/pipeline/Pipeline.h"
#include "ui/CalibrationWizard.h"
#include "ui/ColorBar.h"
#include "ui/MainWindow.h"
#include "ui/CoursePanel.h"
#include "ui/CourseView.h"
#include "ui/SourcePanel.h"
#include "ui/StopButton.h"
#include "ui/SuggestionWidget.h"
#include "ui/ViewPair.h"
#include "ui/WindowOverlayView.h"
#include "ui/WindowStatsPanel.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QCheckBox>
#include <QDockWidget>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QSlider>
#include <QStatusBar>
#include <QListWidget>
#include <QRegularExpression>
#include <QSettings>
#include <QStandardPaths>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QPushButton>

#include <condition_variable>
#include <mutex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace stereoavoid;

namespace {

// After a pause: the pipeline idle, the result of a frame in flight at the pause delivered and
// painted. Nothing more comes until play or a step.
[[nodiscard]] bool settleOnTheLastFrame(const Pipeline &pipeline, MainWindow &window)
{
    if (!QTest::qWaitFor([&] { return pipeline.isIdle(); }, 10000))
        return false;
    QCoreApplication::processEvents(); // a result posted before the pipeline fell idle
    window.renderNow();
    return true;
}

// The window at a given size, shown and active, playing the sample in a loop.
struct SampleWindow {
    Pipeline pipeline;
    MainWindow window{pipeline, Settings{}};

    bool start(QSize size = QSize(1280, 800), double fps = 10.0)
    {
        window.resize(size);
        window.show();
        window.activateWindow();
        if (!QTest::qWaitForWindowActive(&window))
            return false;
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        sample.loop = true;
        sample.framesPerSecond = fps;
        return window.openSource(sample);
    }
    ~SampleWindow() { pipeline.stop(); }
};

// A widget's rectangle in its window's pixels.
QRect inWindow(const QWidget *w)
{
    return QRect(w->mapTo(w->window(), QPoint(0, 0)), w->size());
}

// Brings the dock that holds `w` to the front of its tabs.
void raiseDockOf(QWidget *w)
{
    for (QWidget *p = w; p; p = p->parentWidget()) {
        if (auto *dock = qobject_cast<QDockWidget *>(p)) {
            dock->raise();
            return;
        }
    }
}

} // namespace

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
        QVERIFY(settleOnTheLastFrame(pipeline, window));
        const auto meanOfShown = [&] { return window.shownResult()->frame.report.decision.decisions.of(DecisionMethod::Mean); };
        QTRY_VERIFY_WITH_TIMEOUT(window.suggestionWidget()->suggestion() == meanOfShown(), 5000);
        QVERIFY(window.suggestionWidget()->suggestion() != Direction::Forward); // mean never says forward on the sample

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

    // The disparity view shows the map the decisions used; the raw map, with its holes, on request.
    void theViewShowsTheFilledMapOrTheRaw()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        sample.framesPerSecond = 0.0;
        QVERIFY(window.openSource(sample));
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        pipeline.pause();
        QTest::qWait(300);
        auto *view = window.findChild<WindowOverlayView *>(QStringLiteral("disparityView"));
        auto *raw = window.findChild<QAction *>(QStringLiteral("rawMapAction"));
        QVERIFY(view && raw);
        QVERIFY(!raw->isChecked());
        const QImage filled = view->grab().toImage();
        raw->trigger();
        const QImage unfilled = view->grab().toImage();
        QCOMPARE(filled.size(), unfilled.size());
        int differing = 0;
        for (int y = 0; y < filled.height(); y += 2)
            for (int x = 0; x < filled.width(); x += 2)
                differing += filled.pixel(x, y) != unfilled.pixel(x, y);
        QVERIFY2(differing > 100, qPrintable(QString::number(differing)));
        raw->trigger();
        QCOMPARE(view->grab().toImage(), filled);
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

    // A recording whose calibration cannot be read is refused as headless refuses it, with the
    // reader's message; the source before stays. With a calibration chosen, it plays.
    void aRecordingWithABrokenCalibrationIsRefused()
    {
        QTemporaryDir recording;
        const QString pairs = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/");
        QVERIFY(QDir(recording.path()).mkpath(QStringLiteral("frames")));
        QVERIFY(QFile::copy(pairs + "chair01_left.jpg", recording.filePath("frames/0_left.jpg")));
        QVERIFY(QFile::copy(pairs + "chair01_right.jpg", recording.filePath("frames/0_right.jpg")));
        for (const auto &[name, text] : {std::pair{"session.json", QByteArray(R"({"format":"stereoavoid-session","version":1,"calibration":"calibration.yaml"})")},
                                         std::pair{"calibration.yaml", QByteArray("garbage: [\n")},
                                         std::pair{"frames.jsonl", QByteArray(R"({"left":"frames/0_left.jpg","right":"frames/0_right.jpg"})" "\n")}}) {
            QFile f(recording.filePath(QLatin1String(name)));
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(text);
        }
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.show();
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        QVERIFY(window.openSource(sample));
        SourceChoice replay;
        replay.spec = QStringLiteral("replay:") + recording.path();
        QVERIFY(!window.openSource(replay));
        const QString expected = recording.path()
            + QStringLiteral("/calibration.yaml: line 1: a [ or { is never closed");
        QCOMPARE(QString::fromStdString(window.lastOpenFailure().message), expected);
        QVERIFY(window.lastOpenFailure().kind == SourceError::Kind::Unavailable);
        auto *state = window.sourcePanel()->findChild<QLabel *>(QStringLiteral("sourceState"));
        QVERIFY2(state->text().contains(expected.toHtmlEscaped()), qPrintable(state->text()));
        auto *current = window.sourcePanel()->findChild<QLabel *>(QStringLiteral("currentSource"));
        QVERIFY(current->text().contains(QLatin1String("sample")));
        QVERIFY(window.calibration()); // the sample's, still

        QVERIFY(window.loadCalibration(pairs + "stereo.yaml"));
        QVERIFY(window.openSource(replay));
        QVERIFY(current->text().contains(recording.path()));
        pipeline.stop();
    }

    // A bad line of a recording, after its good frames: the window shows each frame, then says
    // the line, with the file and its number.
    void aBadRecordingLineIsSaidAfterTheFramesBeforeIt()
    {
        QTemporaryDir recording;
        const QString pairs = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/");
        QVERIFY(QDir(recording.path()).mkpath(QStringLiteral("frames")));
        QVERIFY(QFile::copy(pairs + "chair01_left.jpg", recording.filePath("frames/0_left.jpg")));
        QVERIFY(QFile::copy(pairs + "chair01_right.jpg", recording.filePath("frames/0_right.jpg")));
        for (const auto &[name, text] :
             {std::pair{"session.json", QByteArray(R"({"format":"stereoavoid-session","version":1})")},
              std::pair{"frames.jsonl", QByteArray(R"({"left":"frames/0_left.jpg","right":"frames/0_right.jpg"})" "\n"
                                                   R"({"left":7,"right":"frames/0_right.jpg"})" "\n")}}) {
            QFile f(recording.filePath(QLatin1String(name)));
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(text);
        }
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.setRenderEveryResult(true);
        window.show();
        SourceChoice replay;
        replay.spec = QStringLiteral("replay:") + recording.path();
        replay.framesPerSecond = 0.0;
        QVERIFY(window.openSource(replay));
        const QString expected = recording.path() + QStringLiteral(R"(/frames.jsonl:2: "left" is not a file name)");
        QTRY_COMPARE_WITH_TIMEOUT(window.sourcePanel()->lastMessage(), expected, 20000);
        QTRY_COMPARE_WITH_TIMEOUT(window.framesShown(), 1LL, 5000);
        QVERIFY(window.shownResult()->frame.report.source.ends_with("/frames/0_left.jpg"));
        QVERIFY(window.statusBar()->currentMessage().contains(expected));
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
        // A frame in flight at the pause is still shown; none after it.
        QVERIFY(settleOnTheLastFrame(pipeline, window));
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
        QVERIFY(settleOnTheLastFrame(pipeline, window));

        CalibrationWizard *wizard = window.openCalibrationWizard();
        QVERIFY(wizard->hasLiveSource());
        wizard->setBoard(ChessboardSpec{cv::Size(6, 4), 0.030});
        QVERIFY(wizard->addLivePair());
        window.renderNow(); // a frame in flight at the pause is the newest the wizard took: on screen now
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

    // SPEC 5: a button and a key, Escape, wherever the focus is; released only on purpose.
    void escapeLatchesTheStopWhereverTheFocusIs()
    {
        SampleWindow w;
        QVERIFY(w.start());
        MainWindow &window = w.window;
        SuggestionLink &link = window.suggestionLink();
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        StopButton *button = window.stopButton();
        QCOMPARE(button->text(), QStringLiteral("STOP (Esc)"));
        QVERIFY(!link.operatorStop());

        // In a spin box: Escape latches it, and a second Escape does not release it.
        auto *spin = window.findChild<QAbstractSpinBox *>(QStringLiteral("threshold"));
        QVERIFY(spin);
        raiseDockOf(spin);
        spin->setFocus(Qt::OtherFocusReason);
        QTRY_VERIFY(spin->hasFocus());
        QTest::keyClick(spin, Qt::Key_Escape);
        QVERIFY(link.operatorStop());
        QCOMPARE(button->text(), QStringLiteral("STOPPED \u2013 release (Ctrl+R)"));
        QCOMPARE(window.suggestionWidget()->caption(), QStringLiteral("STOP: operator STOP"));
        QTest::keyClick(spin, Qt::Key_Escape);
        QVERIFY(link.operatorStop());
        QTest::keyClick(spin, Qt::Key_Escape, Qt::ShiftModifier); // a held Shift still stops, never releases
        QVERIFY(link.operatorStop());
        // A fresh result does not end it.
        const long long shown = window.framesShown();
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() > shown, 10000);
        QVERIFY(link.operatorStop());
        QVERIFY(window.suggestionWidget()->showsStopSign());

        // The button releases it (a second, deliberate act), and latches it again.
        QTest::mouseClick(button, Qt::LeftButton);
        QVERIFY(!link.operatorStop());
        QCOMPARE(button->text(), StopButton::freeText());
        QTest::mouseClick(button, Qt::LeftButton);
        QVERIFY(link.operatorStop());
        // Ctrl+R releases it, from a field too.
        QTest::keyClick(spin, Qt::Key_R, Qt::ControlModifier);
        QVERIFY(!link.operatorStop());

        // On a slider and in the window itself.
        auto *slider = window.findChild<QSlider *>(QStringLiteral("threshold-slider"));
        slider->setFocus(Qt::OtherFocusReason);
        QTRY_VERIFY(slider->hasFocus());
        QTest::keyClick(slider, Qt::Key_Escape);
        QVERIFY(link.operatorStop());
        link.setOperatorStop(false);
        QTest::keyClick(&window, Qt::Key_Escape);
        QVERIFY(link.operatorStop());
        QVERIFY(window.stopAction()->shortcuts().contains(QKeySequence(Qt::Key_Escape)));
        QCOMPARE(window.releaseAction()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_R));
    }

    // Space, the arrows and 1/2/3 belong to the field that has the focus; elsewhere they pause,
    // step and choose the method.
    void plainKeysStayInTheFieldThatHasTheFocus_data()
    {
        QTest::addColumn<QString>("field");
        QTest::addColumn<int>("key");
        QTest::addColumn<bool>("fieldChanges"); // the field's value moves with the key
        QTest::newRow("T slider, Right") << QStringLiteral("threshold-slider") << int(Qt::Key_Right) << true;
        QTest::newRow("T slider, Left") << QStringLiteral("threshold-slider") << int(Qt::Key_Left) << true;
        QTest::newRow("T slider, Space") << QStringLiteral("threshold-slider") << int(Qt::Key_Space) << false;
        QTest::newRow("T slider, 1") << QStringLiteral("threshold-slider") << int(Qt::Key_1) << false;
        QTest::newRow("T spin box, Left") << QStringLiteral("threshold") << int(Qt::Key_Left) << false;
        QTest::newRow("T spin box, Space") << QStringLiteral("threshold") << int(Qt::Key_Space) << false;
        QTest::newRow("swap check box, Space") << QStringLiteral("swapLeftRight") << int(Qt::Key_Space) << true;
        QTest::newRow("method combo box, Right") << QStringLiteral("method") << int(Qt::Key_Right) << false;
    }

    void plainKeysStayInTheFieldThatHasTheFocus()
    {
        QFETCH(QString, field);
        QFETCH(int, key);
        QFETCH(bool, fieldChanges);
        SampleWindow w;
        QVERIFY(w.start());
        MainWindow &window = w.window;
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        Settings s = window.settings();
        s.decision.method = DecisionMethod::Threshold; // so that 1 (mean) shows
        window.applySettings(s);
        auto *pause = window.findChild<QAction *>(QStringLiteral("pauseAction"));
        auto *step = window.findChild<QAction *>(QStringLiteral("stepAction"));
        QSignalSpy paused(pause, &QAction::triggered);
        QSignalSpy stepped(step, &QAction::triggered);

        auto *target = window.findChild<QWidget *>(field);
        QVERIFY2(target, qPrintable(field));
        raiseDockOf(target);
        target->setFocus(Qt::OtherFocusReason);
        QTRY_VERIFY(target->hasFocus());
        const auto valueOf = [&] {
            if (auto *slider = qobject_cast<QSlider *>(target))
                return QVariant(slider->value());
            if (auto *box = qobject_cast<QCheckBox *>(target))
                return QVariant(box->isChecked());
            return QVariant();
        };
        const QVariant before = valueOf();
        QTest::keyClick(target, Qt::Key(key));
        QCOMPARE(paused.count(), 0);
        QCOMPARE(stepped.count(), 0);
        QVERIFY(!w.pipeline.isPaused());
        QVERIFY(window.sourcePanel()->isPlaying());
        QVERIFY(window.settings().decision.method == DecisionMethod::Threshold);
        if (fieldChanges)
            QVERIFY2(valueOf() != before, qPrintable(valueOf().toString()));
        // The run goes on: a fresh frame comes.
        const long long shown = window.framesShown();
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() > shown, 10000);

        // The same key outside a field does what the menu says.
        QTest::keyClick(&window, Qt::Key(key));
        if (key == Qt::Key_Space) {
            QCOMPARE(paused.count(), 1);
            QVERIFY(w.pipeline.isPaused());
        } else if (key == Qt::Key_1) {
            QVERIFY(window.settings().decision.method == DecisionMethod::Mean);
        } else {
            QCOMPARE(stepped.count(), 1);
            QVERIFY(!window.sourcePanel()->isPlaying());
        }
    }

    // The STOP above the views at either size: in the central widget, not covered, red.
    void theStopButtonIsAlwaysInSight_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1280x800") << QSize(1280, 800);
        QTest::newRow("1920x1080") << QSize(1920, 1080);
    }

    void theStopButtonIsAlwaysInSight()
    {
        QFETCH(QSize, size);
        SampleWindow w;
        QVERIFY(w.start(size));
        MainWindow &window = w.window;
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        // Every dock closed or floating cannot take it away: it is not in one.
        for (QDockWidget *dock : window.findChildren<QDockWidget *>())
            QVERIFY(!dock->isAncestorOf(window.stopButton()));
        QVERIFY(window.centralWidget()->isAncestorOf(window.stopButton()));
        for (QDockWidget *dock : window.findChildren<QDockWidget *>())
            dock->close();
        QVERIFY(window.stopButton()->isVisible());
        const QRect button = inWindow(window.stopButton());
        QVERIFY(window.rect().contains(button));
        QCOMPARE(window.childAt(button.center()), window.stopButton());
        const QImage shot = window.grab().toImage();
        const QColor fill = shot.pixelColor(button.left() + 6, button.center().y());
        QVERIFY2(fill.red() > 150 && fill.green() < 60 && fill.blue() < 80, qPrintable(fill.name()));
    }

    // The reference and the disparity view show the image at one scale, a pixel of one level with
    // (side by side) or above (stacked) the same pixel of the other; the colour bar is outside both.
    void theTwoViewsShowTheSamePixelsAtOneScale_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::addColumn<int>("arrangement"); // -1: left to choose, 0: side by side, 1: stacked
        for (const QSize size : {QSize(1280, 800), QSize(1920, 1080)}) {
            const QString name = QStringLiteral("%1x%2").arg(size.width()).arg(size.height());
            QTest::newRow(qPrintable(name + QStringLiteral(", left to choose"))) << size << -1;
            QTest::newRow(qPrintable(name + QStringLiteral(", side by side"))) << size << 0;
            QTest::newRow(qPrintable(name + QStringLiteral(", stacked"))) << size << 1;
        }
    }

    void theTwoViewsShowTheSamePixelsAtOneScale()
    {
        QFETCH(QSize, size);
        QFETCH(int, arrangement);
        SampleWindow w;
        QVERIFY(w.start(size));
        MainWindow &window = w.window;
        if (arrangement >= 0)
            window.setStacked(arrangement == 1);
        else
            window.viewPair()->setArrangement(std::nullopt); // whatever an earlier test saved
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        auto *reference = window.findChild<WindowOverlayView *>(QStringLiteral("referenceView"));
        auto *disparity = window.findChild<WindowOverlayView *>(QStringLiteral("disparityView"));
        auto *bar = window.findChild<ColorBar *>(QStringLiteral("colorBar"));
        const QTransform r = reference->imageToWidget();
        const QTransform d = disparity->imageToWidget();
        QVERIFY(!r.isIdentity());
        QCOMPARE(r, d); // the same scale and offset inside equal cells
        QCOMPARE(reference->size(), disparity->size());
        const bool stacked = window.isStacked();
        if (arrangement >= 0)
            QCOMPARE(stacked, arrangement == 1);
        for (const QPointF pixel : {QPointF(0.5, 0.5), QPointF(320.5, 240.5), QPointF(639.5, 479.5)}) {
            const QPointF a = reference->mapTo(&window, r.map(pixel));
            const QPointF b = disparity->mapTo(&window, d.map(pixel));
            if (stacked) {
                QCOMPARE(a.x(), b.x());
                QVERIFY(b.y() > a.y());
            } else {
                QCOMPARE(a.y(), b.y());
                QVERIFY(b.x() > a.x());
            }
        }
        QVERIFY(!inWindow(bar).intersects(inWindow(reference)));
        QVERIFY(!inWindow(bar).intersects(inWindow(disparity)));
        QVERIFY(window.rect().contains(inWindow(bar)));
        QVERIFY(bar->isVisible());
        // Left to choose, the arrangement is the one that shows the images larger.
        if (arrangement < 0) {
            const ViewPair *pair = window.viewPair();
            QVERIFY(pair->scaleFor(stacked) >= pair->scaleFor(!stacked));
        }
    }

    // Two-line cells (a mean in px and m, "100 % blind" under the valid share) are never clipped.
    void theStatisticsAreNeverClipped_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1280x800") << QSize(1280, 800);
        QTest::newRow("1920x1080") << QSize(1920, 1080);
    }

    void theStatisticsAreNeverClipped()
    {
        QFETCH(QSize, size);
        SampleWindow w;
        QVERIFY(w.start(size, 0.0));
        MainWindow &window = w.window;
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= 1, 20000);
        w.pipeline.stop(); // nothing new overwrites the report below
        QCoreApplication::processEvents();
        window.renderNow(); // what had come already
        auto *panel = window.findChild<WindowStatsPanel *>();
        QVERIFY(panel);
        // The widest numbers there are: a far mean with its metres, 100 % blind, a long count.
        FrameReport report = window.shownResult()->frame.report;
        QVERIFY(report.calibration.has_value());
        for (int k = 0; k < kWindowCount; ++k) {
            WindowStats &stats = report.decision.stats.windows[static_cast<std::size_t>(k)];
            WindowSummary &summary = report.decision.summaries[static_cast<std::size_t>(k)];
            stats.blind = stats.pixels;
            stats.valid = stats.pixels;
            stats.above = 1234567;
            summary.mean = 249.96;
            summary.known = 1.0;
        }
        report.decision.summaries[0].unknown = true;
        report.decision.summaries[0].known = 0.245;
        panel->setReport(report);
        const auto clipped = [&] {
            QStringList list;
            for (QLabel *label : panel->findChildren<QLabel *>()) {
                const QSize need = label->sizeHint();
                if (label->width() < need.width() || label->height() < need.height())
                    list << QStringLiteral("%1 '%2' %3x%4 < %5x%6")
                                .arg(label->objectName(), label->text())
                                .arg(label->width())
                                .arg(label->height())
                                .arg(need.width())
                                .arg(need.height());
            }
            if (!window.rect().contains(inWindow(panel)))
                list << QStringLiteral("the panel is outside the window");
            return list;
        };
        QTRY_VERIFY2(clipped().isEmpty(), qPrintable(clipped().join(QLatin1String("; "))));
        QVERIFY(panel->findChild<QLabel *>(QStringLiteral("centerValid"))->text().contains(QLatin1String("100 % blind")));
        QVERIFY(panel->findChild<QLabel *>(QStringLiteral("rightMean"))->text().contains(QLatin1String(" m")));
        // The operator makes the dock as narrow as it goes: still nothing clipped.
        auto *dock = window.findChild<QDockWidget *>(QStringLiteral("suggestionDock"));
        window.resizeDocks({dock}, {1}, Qt::Horizontal);
        QTRY_COMPARE(dock->width(), dock->minimumSizeHint().width());
        QTRY_VERIFY2(clipped().isEmpty(), qPrintable(clipped().join(QLatin1String("; "))));
    }

    void theSwapOfLeftAndRightIsAChoiceOfTheSource()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        SourcePanel *panel = window.sourcePanel();
        auto *swap = panel->findChild<QCheckBox *>(QStringLiteral("swapLeftRight"));
        QVERIFY(swap);
        QVERIFY(!panel->choice().swapLeftRight);
        SourceChoice video;
        video.spec = QStringLiteral("video:/data/run.avi");
        video.swapLeftRight = true;
        panel->showChoice(video);
        QVERIFY(swap->isChecked());
        QVERIFY(panel->choice().swapLeftRight);
        QCOMPARE(panel->choice().spec, video.spec);
        swap->setChecked(false);
        QVERIFY(!panel->choice().swapLeftRight);
    }

    void fitsA1024x768Screen()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        QVERIFY2(window.minimumSizeHint().width() <= 1024 && window.minimumSizeHint().height() <= 740,
                 qPrintable(QStringLiteral("%1x%2").arg(window.minimumSizeHint().width()).arg(window.minimumSizeHint().height())));
    }

    // A camera takes seconds to open (enumeration, Format7, its factory calibration): the window
    // goes on meanwhile, STOP works, and the operator can cancel; a cancelled source never plays.
    void aSimulatedCourseDrivesTheRobotInTheCourseView()
    {
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.resize(1280, 800);
        window.show();
        SourceChoice course;
        course.spec = QStringLiteral("sim:corridor");
        course.framesPerSecond = 0.0; // as fast as decided on
        QVERIFY(window.openSource(course));
        auto *panel = window.findChild<CoursePanel *>();
        QVERIFY(panel && panel->hasSource());
        QVERIFY(!panel->visibleRegion().isEmpty()); // its dock came to the front
        CourseView *view = panel->view();
        QTRY_VERIFY_WITH_TIMEOUT(view->scene().robot && view->scene().robot->x > 0.1, 20000);

        // The operator's STOP stops the simulated robot too; the release lets it go on.
        window.stopAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(pipeline.isIdle(), 5000);
        const long long shown = window.framesShown();
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= shown + 3, 10000);
        const double stoppedAt = view->scene().robot->x;
        QTRY_VERIFY_WITH_TIMEOUT(window.framesShown() >= shown + 6, 10000);
        QCOMPARE(view->scene().robot->x, stoppedAt);
        window.releaseAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(view->scene().robot->x > stoppedAt, 10000);

        // Reset: back to the start, the path begun again.
        panel->findChild<QPushButton *>(QStringLiteral("courseReset"))->click();
        QCOMPARE(view->scene().robot->x, 0.0);
        QVERIFY(view->scene().tracks.front().path.size() <= 2);

        // Another kind of source: the course view lets go of it.
        SourceChoice sample;
        sample.spec = QStringLiteral("sample");
        QVERIFY(window.openSource(sample));
        QVERIFY(!panel->hasSource());
        pipeline.stop();
    }

    void theWindowGoesOnWhileASourceOpens()
    {
        std::mutex mutex;
        std::condition_variable released;
        bool gateOpen = false;
        std::atomic<bool> opening{false};
        Pipeline pipeline;
        MainWindow window(pipeline, Settings{});
        window.setSourceFactory([&](const SourceChoice &, const SourceOptions &options) {
            opening = true;
            std::unique_lock lock(mutex);
            released.wait(lock, [&] { return gateOpen; });
            return openSource("sample", options);
        });
        window.show();
        SourceChoice camera;
        camera.spec = QStringLiteral("dc1394");
        // openSource() runs the window's events until the opening ends, so the operator's part
        // is played by a timer meanwhile: it sees the opening, presses STOP, then cancels.
        int ticksWhileOpening = 0;
        QString buttonText;
        bool stoppedWhileOpening = false;
        QTimer operatorHand;
        connect(&operatorHand, &QTimer::timeout, [&] {
            if (!opening.load() || !window.isOpening())
                return;
            if (++ticksWhileOpening == 3) {
                buttonText = window.sourcePanel()->findChild<QPushButton *>(QStringLiteral("openSource"))->text();
                window.stopButton()->click();
                stoppedWhileOpening = window.suggestionLink().operatorStop();
            } else if (ticksWhileOpening == 6) {
                window.sourcePanel()->findChild<QPushButton *>(QStringLiteral("openSource"))->click();
            }
        });
        operatorHand.start(5);
        QVERIFY(!window.openSource(camera)); // cancelled
        operatorHand.stop();
        QCOMPARE(ticksWhileOpening, 6);
        QCOMPARE(buttonText, QStringLiteral("Cancel opening"));
        QVERIFY(stoppedWhileOpening);
        QVERIFY2(window.sourcePanel()->lastMessage().contains(QLatin1String("cancelled")),
                 qPrintable(window.sourcePanel()->lastMessage()));
        QVERIFY(!window.isOpening());
        {
            const std::lock_guard lock(mutex);
            gateOpen = true;
        }
        released.notify_all();
        QTest::qWait(300);
        QCOMPARE(window.framesShown(), 0);
        QVERIFY(!pipeline.isRunning());
        // Opened to the end, it plays.
        opening = false;
        QVERIFY(window.openSource(camera));
        QTRY_VERIFY(window.framesShown() > 0);
        pipeline.stop();
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
