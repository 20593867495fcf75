// The stereo module on the raw Bumblebee2 scenes: rectified, matched and decided.
#include "core/calibration/CalibrationReader.h"
#include "core/decision/Decision.h"
#include "core/io/ImagePairReader.h"
#include "core/stereo/StereoProcessor.h"

#include <QTest>

#include <algorithm>
#include <cmath>
#include <vector>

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

    // --downscale 2 on a real scene: where both maps matched a textured surface, the disparity is
    // half the full-resolution one (SPEC 2: pixels at the processed resolution).
    void halfResolutionHalvesTheDisparity()
    {
        const std::string folder = STEREOAVOID_TEST_DATA "/bumblebee2/";
        auto calibration = readCalibration(folder + "stereo.yaml");
        QVERIFY(calibration);
        auto pair = readImagePair(folder + "chair01_left.jpg", folder + "chair01_right.jpg");
        QVERIFY(pair);
        StereoProcessor full, half;
        full.setCalibration(*calibration);
        half.setCalibration(*calibration);
        QVERIFY(half.setDownscale(2));
        MatcherParameters halfRange;
        halfRange.range.numDisparities = 128; // the same depths as 256 at full size
        QVERIFY(half.setMatcherParameters(halfRange));
        auto f = full.process(pair->left, pair->right);
        auto h = half.process(pair->left, pair->right);
        QVERIFY(f && h);
        QCOMPARE(h->rectifiedLeft.size(), cv::Size(320, 240));
        QCOMPARE(h->rectifiedLeft.channels(), 1);
        QCOMPARE(h->disparity.width(), 320);
        QCOMPARE(h->disparity.height(), 240);
        // The view still shows the full image, in colour.
        const cv::Mat view = h->view.image();
        QCOMPARE(view.size(), cv::Size(640, 480));
        QCOMPARE(view.channels(), 3);

        std::vector<double> ratios;
        for (int v = 10; v < 230; ++v) {
            for (int u = 110; u < 310; ++u) {
                const float dh = h->disparity.pixels(v, u);
                // The full-size pixels the half-size one covers, all matched and on one surface.
                const float d0 = f->disparity.pixels(2 * v, 2 * u), d1 = f->disparity.pixels(2 * v + 1, 2 * u + 1);
                if (std::isnan(dh) || std::isnan(d0) || std::isnan(d1) || dh < 4.0f || std::abs(d0 - d1) > 1.0f)
                    continue;
                ratios.push_back(0.5 * (d0 + d1) / dh);
            }
        }
        QVERIFY2(ratios.size() > 5000, qPrintable(QString::number(ratios.size())));
        std::nth_element(ratios.begin(), ratios.begin() + std::ptrdiff_t(ratios.size() / 2), ratios.end());
        const double medianRatio = ratios[ratios.size() / 2];
        qInfo("full / half disparity, median over %zu pixels: %.3f", ratios.size(), medianRatio);
        QVERIFY2(std::abs(medianRatio - 2.0) < 0.1, qPrintable(QString::number(medianRatio)));
    }

    // Uncalibrated, the grey pair is passed on as it is: each frame's own images, never a buffer
    // that the next frame overwrites.
    void passedThroughFramesKeepTheirImages()
    {
        cv::Mat3b a(240, 320, cv::Vec3b(10, 20, 30)), b(240, 320, cv::Vec3b(200, 100, 50));
        StereoProcessor processor;
        auto first = processor.process(a, a);
        QVERIFY(first);
        const cv::Mat kept = first->rectifiedLeft.clone();
        auto second = processor.process(b, b);
        QVERIFY(second);
        QCOMPARE(cv::norm(first->rectifiedLeft, kept, cv::NORM_INF), 0.0);
        QVERIFY(first->rectifiedLeft.data != second->rectifiedLeft.data);
        // The view of an uncalibrated frame is the raw colour image itself.
        QCOMPARE(first->view.image().data, a.data);
    }
};

QTEST_APPLESS_MAIN(TestStereoProcessor)
#include "tst_stereoprocessor.moc"
