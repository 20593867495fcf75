// The Bumblebee2 driver against a simulated IEEE-1394 bus: choosing the camera, configuring
// it, the byte order it reports, streaming the newest frame, timeouts, corrupt frames,
// unplugging, close() from another thread, the factory calibration, its features as camera
// controls and the camera list; and the real libdc1394 bus on a machine without a camera.
#include "FakeDc1394Bus.h"

#include "core/calibration/CalibrationReader.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"
#include "core/capture/dc1394/Dc1394CameraList.h"

#include <QFile>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

using namespace stereoavoid;
using namespace stereoavoid::testing;
using namespace std::chrono_literals;

namespace {

// A real Bumblebee2's factory calibration, from the shared data beside the repository (it
// states no licence, so the project does not copy it).
const QString kTriclops = STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal";

} // namespace

class TestBumblebee2Camera : public QObject
{
    Q_OBJECT

    // The cameras save their factory calibration in the cache folder unless told otherwise:
    // here, not in the home folder.
    QTemporaryDir m_cache;

private slots:
    void initTestCase()
    {
        QVERIFY(m_cache.isValid());
        // Set before any thread runs; QStandardPaths reads it on every call.
        qputenv("XDG_CACHE_HOME", m_cache.path().toLocal8Bit());
    }

    void noCamera_data()
    {
        QTest::addColumn<QString>("enumerateError");
        QTest::newRow("empty bus") << QString();
        QTest::newRow("libdc1394 cannot start (no /dev/fw*)") << "libdc1394 could not start (no IEEE-1394 controller)";
    }

    void noCamera()
    {
        QFETCH(QString, enumerateError);
        auto bus = std::make_shared<FakeDc1394Bus>();
        bus->enumerateError = enumerateError.toStdString();
        Bumblebee2Camera camera(optionsFor(bus));
        StatusLog log;
        camera.setStatusListener(log.listener());
        const auto opened = camera.open();
        QVERIFY(!opened);
        QVERIFY2(contains(opened.error(), "no camera found"), opened.error().c_str());
        QVERIFY(!camera.isOpen());
        const auto states = log.states();
        QVERIFY(indexOf(states, SourceState::Searching) == 0);
        QVERIFY(indexOf(states, SourceState::Failed) == 1);
        QVERIFY(camera.status().state == SourceState::Failed);
    }

    // Format7 mode 3 at the camera's full size, the packet size that gives the frame rate
    // asked for (8000 packets a second at ISO 400), and the registers that fix the order.
    void configuration_data()
    {
        QTest::addColumn<quint32>("width");
        QTest::addColumn<quint32>("height");
        QTest::addColumn<double>("fps");
        QTest::addColumn<quint32>("packet");
        QTest::newRow("BB2-03S2 640x480 at 48 fps: ceil(614400 * 48 / 8000) = 3687 -> 3688") << 640u << 480u << 48.0 << 3688u;
        QTest::newRow("BB2-08S2 1024x768 at 20 fps: 3932.16 -> 3936") << 1024u << 768u << 20.0 << 3936u;
        QTest::newRow("640x480 as fast as possible: the largest packet") << 640u << 480u << 0.0 << 4096u;
        QTest::newRow("640x480 at 100 fps: more than ISO 400 carries, the largest packet") << 640u << 480u << 100.0 << 4096u;
        QTest::newRow("640x480 at 1 fps: 76.8 -> 80") << 640u << 480u << 1.0 << 80u;
    }

    void configuration()
    {
        QFETCH(quint32, width);
        QFETCH(quint32, height);
        QFETCH(double, fps);
        QFETCH(quint32, packet);
        auto bus = bumblebeeBus();
        bus->maxSize = {width, height};
        Bumblebee2Options options = optionsFor(bus);
        options.frameRate = fps;
        Bumblebee2Camera camera(options);
        const auto opened = camera.open();
        QVERIFY2(opened, opened ? "" : opened.error().c_str());
        QVERIFY(!bus->packetSizes().empty());
        QCOMPARE(bus->packetSizes().back(), std::uint32_t(packet));
        QVERIFY(bus->coding() == Dc1394Coding::Raw16);
        const auto writes = bus->writes();
        QVERIFY(std::find(writes.begin(), writes.end(), std::pair<std::uint64_t, std::uint32_t>{0x1048, 0x80000000}) != writes.end());
        QVERIFY(std::find(writes.begin(), writes.end(), std::pair<std::uint64_t, std::uint32_t>{0x884, 0x82000000}) != writes.end());
        const auto calls = bus->calls();
        QVERIFY(std::find(calls.begin(), calls.end(), "iso 400") != calls.end());
        QVERIFY(std::find(calls.begin(), calls.end(), "transmission on") != calls.end());

        bus->push(stereoFrame(1, {width, height}));
        const auto pair = camera.grab(1s);
        QVERIFY2(pair, pair ? "" : pair.error().message.c_str());
        QCOMPARE(pair->left.size(), cv::Size(int(width), int(height)));
    }

    // Which camera comes first in each 16-bit pixel is what the camera reports in 0x1048 after
    // the driver asks for Point Grey's little-endian order, not what the driver assumes.
    void byteOrder_data()
    {
        QTest::addColumn<quint32>("initial"); // 0: no such register
        QTest::addColumn<bool>("ignoresWrites");
        QTest::addColumn<bool>("swap");
        QTest::addColumn<bool>("leftIsLeft");
        QTest::addColumn<QString>("warning");
        const QString stuck = "^IMAGE_DATA_FORMAT \\(0x1048\\) reads 0x80000001 after 0x80000000 was written: big-endian, left camera first$";
        QTest::newRow("was big-endian, takes the write: right camera first") << 0x80000001u << false << false << true << QString();
        QTest::newRow("little-endian already") << 0x80000000u << false << false << true << QString();
        QTest::newRow("little-endian, ignores the write") << 0x80000000u << true << false << true << QString();
        QTest::newRow("big-endian, ignores the write: read back, left camera first")
            << 0x80000001u << true << false << true << stuck;
        QTest::newRow("big-endian, ignores the write, swapLeftRight on top") << 0x80000001u << true << true << false << stuck;
        QTest::newRow("no IMAGE_DATA_FORMAT register: right camera first")
            << 0u << false << false << true << "^camera has no IMAGE_DATA_FORMAT register";
    }

    void byteOrder()
    {
        QFETCH(quint32, initial);
        QFETCH(bool, ignoresWrites);
        QFETCH(bool, swap);
        QFETCH(bool, leftIsLeft);
        QFETCH(QString, warning);
        auto bus = bumblebeeBus();
        if (initial == 0)
            bus->registers.erase(kImageDataFormatRegister);
        else
            bus->registers[kImageDataFormatRegister] = initial;
        if (ignoresWrites)
            bus->registersIgnoringWrites.insert(kImageDataFormatRegister);
        Bumblebee2Options options = optionsFor(bus);
        options.swapLeftRight = swap;
        Bumblebee2Camera camera(options);
        if (!warning.isEmpty())
            QTest::ignoreMessage(QtWarningMsg, QRegularExpression(warning));
        QVERIFY(camera.open());
        bus->push(stereoFrame(1)); // the fake camera interleaves it in the order it holds
        const auto pair = camera.grab(1s);
        QVERIFY2(pair, pair ? "" : pair.error().message.c_str());
        QCOMPARE(pair->left.at<cv::Vec3b>(6, 8), leftIsLeft ? kRed : kBlue);
        QCOMPARE(pair->right.at<cv::Vec3b>(6, 8), leftIsLeft ? kBlue : kRed);
    }

    void framesStream_data()
    {
        QTest::addColumn<bool>("swap");
        QTest::newRow("camera order") << false;
        QTest::newRow("swapLeftRight") << true;
    }

    void framesStream()
    {
        QFETCH(bool, swap);
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.swapLeftRight = swap;
        Bumblebee2Camera camera(options);
        StatusLog log;
        camera.setStatusListener(log.listener());
        QVERIFY(camera.open());
        QVERIFY(camera.status().state == SourceState::Streaming);
        const std::uint64_t stamps[] = {1'700'000'000'000'000ull, 1'700'000'000'020'833ull, 1'700'000'000'041'666ull};
        for (int i = 0; i < 3; ++i) {
            bus->push(stereoFrame(stamps[i]));
            const auto pair = camera.grab(1s);
            QVERIFY2(pair, pair ? "" : pair.error().message.c_str());
            QCOMPARE(pair->sequence, (long long)i);
            QCOMPARE(pair->timestampUs, std::int64_t(stamps[i]));
            QCOMPARE(pair->origin, std::string("dc1394:00b09d0100a1b2c3"));
            QCOMPARE(pair->left.type(), CV_8UC3);
            QCOMPARE(pair->left.at<cv::Vec3b>(6, 8), swap ? kBlue : kRed);
            QCOMPARE(pair->right.at<cv::Vec3b>(6, 8), swap ? kRed : kBlue);
            QVERIFY(!bus->frameOutstanding()); // the DMA buffer went back at once
        }
        QCOMPARE(camera.framesSkipped(), 0LL); // a consumer that keeps up skips nothing
        QVERIFY(indexOf(log.states(), SourceState::Searching) == 0);
        QVERIFY(indexOf(log.states(), SourceState::Streaming) == 1);
    }

    // A consumer slower than the camera gets the newest frame in the DMA ring, not the oldest;
    // the older ones go back to the ring at once and are counted.
    void newestFrame_data()
    {
        QTest::addColumn<quint32>("ring");
        QTest::addColumn<bool>("reportsFramesBehind");
        QTest::addColumn<QList<int>>("corrupt"); // which of the five frames, from 1
        QTest::addColumn<qint64>("newest");
        QTest::addColumn<qint64>("skipped");
        QTest::addColumn<qint64>("lostByRing");
        QTest::newRow("5 frames since the last grab, ring of 8: the 5th, 4 skipped")
            << 8u << true << QList<int>{} << 5LL << 4LL << 0LL;
        QTest::newRow("juju's frames_behind of 0: drained all the same") << 8u << false << QList<int>{} << 5LL << 4LL << 0LL;
        QTest::newRow("the newest corrupt: the 4th, never the corrupt one") << 8u << true << QList<int>{5} << 4LL << 4LL << 0LL;
        QTest::newRow("corrupt 3rd and 5th: the 4th") << 8u << false << QList<int>{3, 5} << 4LL << 4LL << 0LL;
        QTest::newRow("ring of 4 full: the newest it holds, the 5th lost by the DMA")
            << 4u << true << QList<int>{} << 4LL << 3LL << 1LL;
    }

    void newestFrame()
    {
        QFETCH(quint32, ring);
        QFETCH(bool, reportsFramesBehind);
        QFETCH(QList<int>, corrupt);
        QFETCH(qint64, newest);
        QFETCH(qint64, skipped);
        QFETCH(qint64, lostByRing);
        auto bus = bumblebeeBus();
        bus->reportsFramesBehind = reportsFramesBehind;
        Bumblebee2Options options = optionsFor(bus);
        options.dmaBuffers = ring;
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        for (int i = 1; i <= 5; ++i) {
            FakeFrame frame = stereoFrame(std::uint64_t(i));
            frame.corrupt = corrupt.contains(i);
            bus->push(frame);
        }
        QCOMPARE(qint64(bus->framesLostToFullRing()), lostByRing);

        const auto pair = camera.grab(1s);
        QVERIFY2(pair, pair ? "" : pair.error().message.c_str());
        QCOMPARE(qint64(pair->timestampUs), newest);
        QCOMPARE(pair->left.at<cv::Vec3b>(6, 8), kRed);
        QCOMPARE(pair->right.at<cv::Vec3b>(6, 8), kBlue);
        QCOMPARE(qint64(camera.framesSkipped()), skipped);
        QVERIFY(!bus->frameOutstanding()); // every buffer went back

        // Caught up: a single new frame comes as it is, and nothing more is skipped.
        bus->push(stereoFrame(6));
        const auto next = camera.grab(1s);
        QVERIFY2(next, next ? "" : next.error().message.c_str());
        QCOMPARE(next->timestampUs, std::int64_t(6));
        QCOMPARE(next->sequence, 1LL);
        QCOMPARE(qint64(camera.framesSkipped()), skipped);
    }

    void mono()
    {
        auto bus = bumblebeeBus(BayerPattern::Mono);
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        QVERIFY(bus->coding() == Dc1394Coding::Mono16);
        FakeFrame frame = stereoFrame(5);
        frame.left.setTo(90);
        frame.right.setTo(40);
        bus->push(frame);
        const auto pair = camera.grab(1s);
        QVERIFY2(pair, pair ? "" : pair.error().message.c_str());
        QCOMPARE(pair->left.type(), CV_8UC1);
        QCOMPARE(int(pair->left.at<std::uint8_t>(3, 3)), 90);
        QCOMPARE(int(pair->right.at<std::uint8_t>(3, 3)), 40);
    }

    void monoAskedOfColourCamera()
    {
        auto bus = bumblebeeBus(BayerPattern::RGGB);
        Bumblebee2Options options = optionsFor(bus);
        options.coding = Bumblebee2Coding::Mono;
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        QVERIFY(bus->coding() == Dc1394Coding::Mono16);
    }

    void timeout()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const auto start = std::chrono::steady_clock::now();
        const auto pair = camera.grab(60ms);
        const auto elapsed = std::chrono::steady_clock::now() - start;
        QVERIFY(!pair);
        QVERIFY(pair.error().kind == GrabError::Kind::Timeout);
        QVERIFY(elapsed >= 50ms);
        QVERIFY(elapsed < 1s);
        // Still usable.
        bus->push(stereoFrame(9));
        QVERIFY(camera.grab(1s));
    }

    void corruptFrame_data()
    {
        QTest::addColumn<int>("damage");
        QTest::newRow("flagged corrupt by libdc1394") << 0;
        QTest::newRow("wrong size: 8x12") << 1;
        QTest::newRow("short buffer: half the bytes") << 2;
    }

    void corruptFrame()
    {
        QFETCH(int, damage);
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        FakeFrame bad = stereoFrame(100);
        if (damage == 0) {
            bad.corrupt = true;
        } else if (damage == 1) {
            bad.width = 8;
        } else {
            bad.left = bad.left.rowRange(0, 6).clone();
            bad.right = bad.right.rowRange(0, 6).clone();
        }
        // Alone in the ring: the grab fails, and the buffer goes back.
        bus->push(bad);
        const auto first = camera.grab(1s);
        QVERIFY(!first);
        QVERIFY(first.error().kind == GrabError::Kind::Failed);
        QVERIFY2(contains(first.error().message, "corrupt frame"), first.error().message.c_str());
        QVERIFY(!bus->frameOutstanding());
        // Behind a good frame: passed over for it.
        bus->push(stereoFrame(200));
        bad.timestampUs = 300;
        bus->push(bad);
        const auto second = camera.grab(1s);
        QVERIFY2(second, second ? "" : second.error().message.c_str());
        QCOMPARE(second->timestampUs, std::int64_t(200));
        QCOMPARE(second->sequence, 0LL);
        QCOMPARE(camera.framesSkipped(), 1LL);
        QVERIFY(!bus->frameOutstanding());
        QVERIFY(camera.status().state == SourceState::Streaming);
    }

    void unplugAndReconnect()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        StatusLog log;
        camera.setStatusListener(log.listener());
        QVERIFY(camera.open());
        bus->push(stereoFrame(10));
        QVERIFY(camera.grab(1s));

        bus->unplug();
        for (int i = 0; i < 3; ++i) {
            const auto lost = camera.grab(200ms);
            QVERIFY(!lost);
        }
        QVERIFY(log.has(SourceState::Reconnecting, "3 failures in a row"));
        QVERIFY(camera.status().state == SourceState::Reconnecting);
        // Transmission off, capture stopped, camera freed: in that order.
        const auto calls = bus->calls();
        const auto off = std::find(calls.rbegin(), calls.rend(), "transmission off");
        const auto stop = std::find(calls.rbegin(), calls.rend(), "capture stop");
        const auto freed = std::find(calls.rbegin(), calls.rend(), "camera free");
        QVERIFY(off != calls.rend() && stop != calls.rend() && freed != calls.rend());
        QVERIFY(off > stop && stop > freed); // reverse iterators: later calls come first

        // Still unplugged: attempts fail and are reported, the grab ends at its timeout.
        const auto stillGone = camera.grab(150ms);
        QVERIFY(!stillGone);
        QVERIFY(log.has(SourceState::Reconnecting, "attempt 1 failed"));

        bus->replug();
        bus->push(stereoFrame(20));
        const auto back = camera.grab(2s);
        QVERIFY2(back, back ? "" : back.error().message.c_str());
        QCOMPARE(back->sequence, 1LL);
        QCOMPARE(back->timestampUs, std::int64_t(20));
        const auto states = log.states();
        const int reconnecting = indexOf(states, SourceState::Reconnecting);
        QVERIFY(reconnecting > 0);
        QVERIFY(indexOf(states, SourceState::Streaming, reconnecting) > reconnecting);
        QVERIFY(camera.status().state == SourceState::Streaming);
    }

    void giveUp()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.maxConsecutiveFailures = 1;
        options.maxReconnectAttempts = 2;
        Bumblebee2Camera camera(options);
        StatusLog log;
        camera.setStatusListener(log.listener());
        QVERIFY(camera.open());
        bus->unplug();
        QVERIFY(!camera.grab(100ms));
        std::optional<GrabError> last;
        for (int i = 0; i < 20 && camera.status().state != SourceState::Failed; ++i) {
            auto r = camera.grab(100ms);
            QVERIFY(!r);
            last = r.error();
        }
        QVERIFY(camera.status().state == SourceState::Failed);
        QVERIFY(log.has(SourceState::Failed, "gave up"));
        QVERIFY(log.has(SourceState::Failed, "2 reconnection attempts"));
        QVERIFY(last && last->kind == GrabError::Kind::Failed);
        // It stays failed, at once, even with the camera back.
        bus->replug();
        const auto after = camera.grab(1s);
        QVERIFY(!after);
        QVERIFY(after.error().kind == GrabError::Kind::Failed);
    }

    void closeFromAnotherThread_data()
    {
        QTest::addColumn<bool>("duringReconnect");
        QTest::newRow("grab waiting for a frame") << false;
        QTest::newRow("grab waiting to reconnect (10 s backoff)") << true;
    }

    void closeFromAnotherThread()
    {
        QFETCH(bool, duringReconnect);
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.maxConsecutiveFailures = 1;
        options.initialBackoff = 10s;
        options.maxBackoff = 10s;
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        if (duringReconnect) {
            bus->unplug();
            QVERIFY(!camera.grab(100ms));
            QVERIFY(camera.status().state == SourceState::Reconnecting);
        }

        std::optional<std::expected<CapturedPair, GrabError>> result;
        std::chrono::steady_clock::duration waited{};
        std::thread grabber([&] {
            const auto start = std::chrono::steady_clock::now();
            result = camera.grab(20s);
            waited = std::chrono::steady_clock::now() - start;
        });
        std::this_thread::sleep_for(150ms);
        const auto closeStart = std::chrono::steady_clock::now();
        camera.close();
        const auto closeTook = std::chrono::steady_clock::now() - closeStart;
        grabber.join();
        QVERIFY(result.has_value());
        QVERIFY(!*result);
        QVERIFY(result->error().kind == GrabError::Kind::EndOfStream);
        QVERIFY2(waited < 1150ms, "grab did not return within 1 s of close()");
        QVERIFY(closeTook < 1s);
        QVERIFY(camera.status().state == SourceState::Closed);
        QCOMPARE(quint64(bus->openGuid()), quint64(0));

        // And it opens again afterwards.
        bus->replug();
        QVERIFY(camera.open());
        bus->push(stereoFrame(77));
        const auto again = camera.grab(1s);
        QVERIFY2(again, again ? "" : again.error().message.c_str());
        QCOMPARE(again->sequence, 0LL);
    }

    void factoryCalibration()
    {
        QTemporaryDir folder;
        QVERIFY(folder.isValid());
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.calibrationFolder = (folder.path() + "/cal").toStdString();
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open());
        QCOMPARE(camera.factoryCalibration(), std::string(kCalibration));
        const std::string expectedPath = options.calibrationFolder + "/bumblebee2-00b09d0100a1b2c3.cal";
        QCOMPARE(camera.calibrationFile(), expectedPath);
        std::ifstream in(expectedPath, std::ios::binary);
        QVERIFY(in.good());
        std::stringstream saved;
        saved << in.rdbuf();
        QCOMPARE(saved.str(), std::string(kCalibration));
    }

    // The real factory calibration, read from the camera's memory, is the calibration that comes
    // with its frames: readCalibration takes it as Point Grey's warps and geometry.
    void factoryCalibrationRectifies()
    {
        QFile file(kTriclops);
        if (!file.open(QIODevice::ReadOnly))
            QSKIP(qPrintable(kTriclops + " is not there (shared data beside the repository)"));
        const std::string text = file.readAll().toStdString();
        QTemporaryDir folder;
        QVERIFY(folder.isValid());
        auto bus = bumblebeeBus();
        storeCalibration(*bus, text);
        Bumblebee2Options options = optionsFor(bus);
        options.calibrationFolder = folder.path().toStdString();
        Bumblebee2Camera camera(options);
        QVERIFY(camera.calibrationFile().empty()); // nothing read before the first open
        QVERIFY(camera.open());
        QCOMPARE(camera.factoryCalibration(), text);
        const std::string calibrationFile = camera.calibrationFile();
        QVERIFY(!calibrationFile.empty());
        const FrameSource &source = camera; // what the app asks after opening the source
        QCOMPARE(source.calibrationFile(), calibrationFile);

        const auto c = readCalibration(calibrationFile);
        QVERIFY2(c, c ? "" : c.error().c_str());
        QVERIFY2(std::abs(c->focalLength() - 819.45) < 0.01, qPrintable(QString::number(c->focalLength())));
        QVERIFY(std::abs(c->baseline() - 0.120022) < 1e-9);
        QVERIFY(c->imageSize == (ImageSize{1024, 768}));
        QVERIFY(c->warp);
        camera.close();
        QCOMPARE(camera.calibrationFile(), calibrationFile); // kept for a reopen
    }

    // With no folder given it is still saved, in the cache folder, so that a live camera is
    // always rectified with its own calibration.
    void factoryCalibrationSavedByDefault()
    {
        auto bus = bumblebeeBus();
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        const QString path = QString::fromStdString(camera.calibrationFile());
        QVERIFY2(path.startsWith(m_cache.path() + '/') && path.endsWith(QLatin1String("/calibration/bumblebee2-00b09d0100a1b2c3.cal")),
                 qPrintable(path));
        QFile saved(path);
        QVERIFY(saved.open(QIODevice::ReadOnly));
        QCOMPARE(saved.readAll(), QByteArray(kCalibration));
    }

    // A folder that cannot be made (a file is in the way): the text is read, nothing is offered
    // for rectification, and capture goes on.
    void factoryCalibrationNotSaved()
    {
        QTemporaryDir folder;
        QVERIFY(folder.isValid());
        QFile blocker(folder.filePath("blocker"));
        QVERIFY(blocker.open(QIODevice::WriteOnly));
        blocker.close();
        auto bus = bumblebeeBus();
        Bumblebee2Options options = optionsFor(bus);
        options.calibrationFolder = (folder.path() + "/blocker/cal").toStdString();
        Bumblebee2Camera camera(options);
        QTest::ignoreMessage(QtWarningMsg, QRegularExpression("could not save the factory calibration to .*/blocker/cal/"
                                                              "bumblebee2-00b09d0100a1b2c3\\.cal$"));
        QVERIFY(camera.open());
        QCOMPARE(camera.factoryCalibration(), std::string(kCalibration));
        QVERIFY(camera.calibrationFile().empty());
        bus->push(stereoFrame(3));
        QVERIFY(camera.grab(1s));
    }

    void noFactoryCalibration()
    {
        auto bus = bumblebeeBus();
        bus->registers[0x1FFC] = 0;
        QTemporaryDir folder;
        Bumblebee2Options options = optionsFor(bus);
        options.calibrationFolder = folder.path().toStdString();
        Bumblebee2Camera camera(options);
        QVERIFY(camera.open()); // capture does not depend on it
        QVERIFY(camera.factoryCalibration().empty());
        QVERIFY(camera.calibrationFile().empty()); // frames are taken as they come
    }

    // This machine has no FireWire hardware: the real bus must say so, not crash.
    void realBusWithoutCamera()
    {
        Bumblebee2Camera camera;
        const auto opened = camera.open();
        if (opened)
            QSKIP("a real IEEE-1394 camera is attached");
        QVERIFY2(contains(opened.error(), "no camera found"), opened.error().c_str());
        QVERIFY(camera.status().state == SourceState::Failed);
        const auto grabbed = camera.grab(10ms);
        QVERIFY(!grabbed);
        camera.close();
    }
};

QTEST_APPLESS_MAIN(TestBumblebee2Camera)
#include "tst_bumblebee2camera.moc"
