// The stereo module on the raw Bumblebee2 scenes: rectified, matched and decided.
#include "core/calibration/CalibrationReader.h"
#include "core/decision/Decision.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/StereoProcessor.h"

#include <QTest>

using namespace stereoavoid;

class TestStereoProcessor : public QObject
{
    Q_OBJECT

private slots:
    void bumblebeeScenes_data()
    {
        QTest::addColumn<QString>("scene");
        QTest::addColumn<int>("kind");
        QTest::addColumn<double>("minimumValid"); // of the columns the matcher searched
        // Measured: bm 33-71 %, sgbm 77-93 % of the searched columns.
        for (const char *scene : {"chair01", "garden01", "lantern01", "stones01", "wall01"}) {
            QTest::addRow("%s, sad (the default)", scene) << QString::fromLatin1(scene) << int(MatcherKind::Sad) << 0.30;
            QTest::addRow("%s, block matching", scene) << QString::fromLatin1(scene) << int(MatcherKind::BlockMatching) << 0.30;
            QTest::addRow("%s, semi-global", scene) << QString::fromLatin1(scene) << int(MatcherKind::SemiGlobal) << 0.70;
        }
    }

    void bumblebeeScenes()
    {
        QFETCH(QString, scene);
        QFETCH(int, kind);
        QFETCH(double, minimumValid);
        const std::string folder = STEREOAVOID_TEST_DATA "/bumblebee2/";
        auto calibration = readCalibration(folder + "stereo.yaml");
        QVERIFY(calibration);
        auto pair = readImagePair(folder + scene.toStdString() + "_left.jpg", folder + scene.toStdString() + "_right.jpg");
        QVERIFY(pair);

        StereoProcessor processor;
        processor.setCalibration(*calibration);
        QVERIFY(processor.setMatcherParameters(MatcherParameters::defaultsFor(static_cast<MatcherKind>(kind))));
        auto frame = processor.process(pair->left, pair->right);
        QVERIFY2(frame, frame ? "" : frame.error().c_str());
        QCOMPARE(frame->rectifiedLeft.cols, 640);
        QCOMPARE(frame->disparity.width(), 640);

        DecisionParameters paper;
        paper.minKnown = 0.0;
        const FrameDecision d = evaluate(frame->disparity, paper);
        const FrameDecision guarded = evaluate(frame->disparity, DecisionParameters{});
        const WindowStats &left = d.stats.windows[LeftWindow];
        if (static_cast<MatcherKind>(kind) == MatcherKind::Sad) {
            // Our matcher is blind only in the first half block: the left window is seen.
            QCOMPARE(frame->disparity.blindColumns, 7);
            QVERIFY(left.valid > left.pixels / 4);
            QVERIFY(!guarded.summaries[LeftWindow].unknown);
            return;
        }
        QCOMPARE(left.valid, 0LL);          // 256 disparities: the left window is blind
        QCOMPARE(left.blind, left.pixels);
        // What was searched is mostly matched.
        const double searched = double(d.stats.windows[CenterWindow].pixels - d.stats.windows[CenterWindow].blind
                                       + d.stats.windows[RightWindow].pixels);
        const double valid = double(d.stats.windows[CenterWindow].valid + d.stats.windows[RightWindow].valid);
        qInfo("%s: %.1f %% of the searched columns valid; mean %s, threshold %s, multi %s", qPrintable(scene),
              100.0 * valid / searched, toString(d.decisions.mean).data(), toString(d.decisions.threshold).data(),
              toString(d.decisions.multi).data());
        QVERIFY2(valid / searched > minimumValid, qPrintable(QString::number(valid / searched)));
        // The paper's zero policy reads the blind left window as free: mean disparity 0, so "mean"
        // says left. The known-share guard never chooses it.
        QVERIFY(d.decisions.mean == Direction::Left);
        QVERIFY(guarded.summaries[LeftWindow].unknown);
        for (Direction g : {guarded.decisions.mean, guarded.decisions.threshold, guarded.decisions.multi})
            QVERIFY2(g != Direction::Left && g != Direction::Stop, toString(g).data());
    }
};

QTEST_APPLESS_MAIN(TestStereoProcessor)
#include "tst_stereoprocessor.moc"
