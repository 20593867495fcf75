// File sources: pairs from folders, side-by-side video, looping, pacing, and close() from another thread.
#include "core/capture/ImageSequenceSource.h"
#include "core/capture/SideBySideVideoSource.h"
#include "core/capture/SourceFactory.h"

#include <QElapsedTimer>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <thread>

using namespace stereoavoid;

class TestFileSources : public QObject
{
    Q_OBJECT

private slots:
    void folderPlaysInOrderThenEnds()
    {
        auto source = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", SourceOptions{});
        QVERIFY2(source, source ? "" : source.error().message.c_str());
        QStringList origins;
        long long expected = 0;
        while (true) {
            auto frame = (*source)->grab(std::chrono::milliseconds(1000));
            if (!frame) {
                QVERIFY(frame.error().kind == GrabError::Kind::EndOfStream);
                break;
            }
            QCOMPARE(frame->sequence, expected++);
            QCOMPARE(frame->left.size(), cv::Size(640, 480));
            QCOMPARE(frame->right.size(), cv::Size(640, 480));
            QVERIFY(frame->timestampUs > 0);
            origins << QFileInfo(QString::fromStdString(frame->origin)).fileName();
        }
        QCOMPARE(origins, (QStringList{"chair01_left.jpg", "garden01_left.jpg", "lantern01_left.jpg", "stones01_left.jpg",
                                       "wall01_left.jpg"}));
    }

    void loopAndPace()
    {
        SourceOptions options;
        options.loop = true;
        options.framesPerSecond = 20.0;
        auto source = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", options);
        QVERIFY(source);
        QElapsedTimer timer;
        timer.start();
        for (int i = 0; i < 8; ++i) // more than the 5 pairs: it starts again
            QVERIFY((*source)->grab(std::chrono::milliseconds(1000)));
        // 8 frames at 20 fps: the first is immediate, then 7 periods of 50 ms.
        QVERIFY2(timer.elapsed() >= 330, qPrintable(QString::number(timer.elapsed())));
    }

    void closeEndsAPacedWait()
    {
        SourceOptions options;
        options.framesPerSecond = 0.2; // one frame every 5 s
        auto source = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", options);
        QVERIFY(source);
        QVERIFY((*source)->grab(std::chrono::milliseconds(1000))); // the first comes at once
        FrameSource *raw = source->get();
        std::thread closer([raw] {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            raw->close();
        });
        QElapsedTimer timer;
        timer.start();
        auto frame = raw->grab(std::chrono::milliseconds(10000));
        closer.join();
        QVERIFY(!frame);
        QVERIFY2(timer.elapsed() < 1000, qPrintable(QString::number(timer.elapsed())));
    }

    void mismatchedPairNamesTheFile()
    {
        QTemporaryDir dir;
        cv::imwrite(dir.filePath(QStringLiteral("a_left.png")).toStdString(), cv::Mat1b(20, 30, uchar(1)));
        cv::imwrite(dir.filePath(QStringLiteral("a_right.png")).toStdString(), cv::Mat1b(20, 40, uchar(1)));
        auto source = openSource("dir:" + dir.path().toStdString(), SourceOptions{});
        QVERIFY(source);
        auto frame = (*source)->grab(std::chrono::milliseconds(1000));
        QVERIFY(!frame);
        QVERIFY(frame.error().kind == GrabError::Kind::Failed);
        QVERIFY2(QString::fromStdString(frame.error().message).contains(QLatin1String("a_right.png: is 40x20")),
                 frame.error().message.c_str());
    }

    void sideBySideVideo()
    {
        QTemporaryDir dir;
        const std::string path = dir.filePath(QStringLiteral("stereo.avi")).toStdString();
        {
            cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                                   cv::Size(320, 120));
            QVERIFY(writer.isOpened());
            for (int i = 0; i < 4; ++i) {
                cv::Mat3b frame(120, 320, cv::Vec3b(0, 0, 0));
                frame.colRange(0, 160).setTo(cv::Vec3b(200, 200, 200)); // bright left half
                writer.write(frame);
            }
        }
        SourceOptions options;
        options.framesPerSecond = 0.0; // as fast as asked
        auto source = openSource("video:" + path, options);
        QVERIFY2(source, source ? "" : source.error().message.c_str());
        int frames = 0;
        while (auto frame = (*source)->grab(std::chrono::milliseconds(1000))) {
            QCOMPARE(frame->left.size(), cv::Size(160, 120));
            QCOMPARE(frame->right.size(), cv::Size(160, 120));
            QVERIFY(cv::mean(frame->left)[0] > 150); // the left half is the left image
            QVERIFY(cv::mean(frame->right)[0] < 50);
            ++frames;
        }
        QCOMPARE(frames, 4);
    }

    void badSpecsAndMissingSources_data()
    {
        QTest::addColumn<QString>("spec");
        QTest::addColumn<bool>("badSpec");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown kind") << "camera:0" << true << "is not a source; allowed: sample, dc1394[:GUID]";
        QTest::newRow("v4l2 without a number") << "v4l2:front" << true << "needs a device number";
        QTest::newRow("dc1394 with a bad GUID") << "dc1394:zz" << true << "GUID in hexadecimal";
        QTest::newRow("missing folder") << "dir:/no/pairs" << false << "/no/pairs: no such folder";
        QTest::newRow("missing video") << "video:/no/run.avi" << false << "/no/run.avi: no such file";
        QTest::newRow("no recording") << "replay:/tmp" << false << "no recording here";
        QTest::newRow("no USB camera") << "v4l2:63" << false << "no V4L2 camera at /dev/video63";
    }

    void badSpecsAndMissingSources()
    {
        QFETCH(QString, spec);
        QFETCH(bool, badSpec);
        QFETCH(QString, message);
        auto source = openSource(spec.toStdString(), SourceOptions{});
        QVERIFY(!source);
        QCOMPARE(source.error().kind == SourceError::Kind::BadSpec, badSpec);
        QVERIFY2(QString::fromStdString(source.error().message).contains(message), source.error().message.c_str());
        // The check alone, opening nothing, tells a malformed spec apart the same way.
        QCOMPARE(!checkSourceSpec(spec.toStdString()), badSpec);
    }

    // --swap-left-right for any source: the images come the other way round, the rest as it was.
    void swappedSourceExchangesTheImages()
    {
        SourceOptions options;
        options.framesPerSecond = 0.0;
        auto straight = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", options);
        options.swapLeftRight = true;
        auto swapped = openSource("dir:" STEREOAVOID_TEST_DATA "/bumblebee2", options);
        QVERIFY(straight && swapped);
        QVERIFY((*swapped)->isOpen());
        QVERIFY(QString::fromStdString((*swapped)->description()).endsWith(QLatin1String("(left and right swapped)")));
        for (int i = 0; i < 2; ++i) {
            auto a = (*straight)->grab(std::chrono::milliseconds(1000));
            auto b = (*swapped)->grab(std::chrono::milliseconds(1000));
            QVERIFY(a && b);
            QCOMPARE(b->sequence, i);
            QCOMPARE(b->origin, a->origin);
            QCOMPARE(cv::norm(a->left, b->right, cv::NORM_L1), 0.0);
            QCOMPARE(cv::norm(a->right, b->left, cv::NORM_L1), 0.0);
            QVERIFY(cv::norm(a->left, b->left, cv::NORM_L1) > 0.0);
        }
        std::vector<SourceState> states;
        (*swapped)->setStatusListener([&](const SourceStatus &status) { states.push_back(status.state); });
        (*swapped)->close();
        QCOMPARE(states.size(), std::size_t(1)); // one "closed", not the inner source's as well
        QVERIFY(states[0] == SourceState::Closed);
    }

    void bundledSampleLoopsWithItsCalibration()
    {
        SourceOptions options;
        options.framesPerSecond = 0.0;
        auto source = openSource("sample", options);
        QVERIFY2(source, source ? "" : source.error().message.c_str());
        QVERIFY(QFile::exists(QString::fromStdString((*source)->calibrationFile())));
        for (int i = 0; i < 7; ++i) {
            auto frame = (*source)->grab(std::chrono::milliseconds(1000));
            QVERIFY(frame);
            QCOMPARE(frame->left.size(), cv::Size(640, 480));
        }
    }
};

QTEST_GUILESS_MAIN(TestFileSources)
#include "tst_filesources.moc"
