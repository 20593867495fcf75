// The Bumblebee2 driver against a simulated IEEE-1394 bus: choosing the camera, configuring
// it, streaming, timeouts, corrupt frames, unplugging, close() from another thread and the
// factory calibration; and the real libdc1394 bus on a machine without a camera.
#include "core/calibration/CalibrationReader.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"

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

#include <sys/eventfd.h>
#include <unistd.h>

using namespace stereoavoid;
using namespace std::chrono_literals;

namespace {

constexpr std::uint64_t kGuid = 0x00b09d0100a1b2c3ull;
constexpr std::uint64_t kOtherGuid = 0x00b09d0100d4e5f6ull;

struct FakeFrame {
    std::vector<std::uint8_t> bytes;
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint64_t timestampUs = 0;
    bool corrupt = false;
};

// A bus with one camera's worth of state, driven by the test: frames are pushed in, the camera
// can be unplugged and plugged back. Its descriptor is a semaphore eventfd holding one count per
// frame waiting, as a real capture descriptor is readable while the ring holds a frame.
class FakeDc1394Bus final : public Dc1394Bus
{
public:
    FakeDc1394Bus()
        : m_fd(::eventfd(0, EFD_SEMAPHORE | EFD_NONBLOCK | EFD_CLOEXEC))
    {
    }
    ~FakeDc1394Bus() override { ::close(m_fd); }

    // Test side.
    std::vector<Dc1394CameraId> cameras;
    std::map<std::uint64_t, std::uint32_t> registers;
    std::string enumerateError;
    Dc1394ImageSize maxSize{16, 12};
    Dc1394PacketLimits limits{4, 4096};

    void push(FakeFrame frame)
    {
        const std::lock_guard lock(m_mutex);
        m_queue.push_back(std::move(frame));
        if (m_capturing)
            signal();
    }
    void unplug()
    {
        const std::lock_guard lock(m_mutex);
        m_plugged = false;
        if (m_capturing)
            signal(); // the descriptor reports the loss, as a vanished device does
    }
    void replug()
    {
        const std::lock_guard lock(m_mutex);
        m_plugged = true;
    }
    std::vector<std::string> calls() const
    {
        const std::lock_guard lock(m_mutex);
        return m_calls;
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> writes() const
    {
        const std::lock_guard lock(m_mutex);
        return m_writes;
    }
    std::vector<std::uint32_t> packetSizes() const
    {
        const std::lock_guard lock(m_mutex);
        return m_packetSizes;
    }
    std::optional<Dc1394Coding> coding() const
    {
        const std::lock_guard lock(m_mutex);
        return m_coding;
    }
    std::uint64_t openGuid() const
    {
        const std::lock_guard lock(m_mutex);
        return m_openGuid;
    }
    bool frameOutstanding() const
    {
        const std::lock_guard lock(m_mutex);
        return m_outstanding;
    }

    // Bus side.
    Dc1394Result<std::vector<Dc1394CameraId>> enumerateCameras() override
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back("enumerate");
        if (!enumerateError.empty())
            return std::unexpected(enumerateError);
        if (!m_plugged)
            return std::vector<Dc1394CameraId>{};
        return cameras;
    }
    Dc1394Result<> openCamera(std::uint64_t guid, int) override
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back("open");
        const bool known = std::any_of(cameras.begin(), cameras.end(), [&](const auto &id) { return id.guid == guid; });
        if (!m_plugged || !known)
            return std::unexpected(std::string("fake: no such camera"));
        m_openGuid = guid;
        return {};
    }
    void closeCamera() override
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back("camera free");
        m_openGuid = 0;
    }
    Dc1394Result<> setIsoSpeed400() override { return alive("iso 400"); }
    Dc1394Result<Dc1394ImageSize> format7Mode3MaxImageSize() override
    {
        if (auto ok = alive("max size"); !ok)
            return std::unexpected(ok.error());
        return maxSize;
    }
    Dc1394Result<> setFormat7Mode3(Dc1394Coding coding, Dc1394ImageSize size, std::uint32_t packetBytes) override
    {
        if (auto ok = alive("format7"); !ok)
            return ok;
        const std::lock_guard lock(m_mutex);
        if (size.width != maxSize.width || size.height != maxSize.height)
            return std::unexpected(std::string("fake: not the full-size region"));
        m_coding = coding;
        m_packetSizes.push_back(packetBytes == 0 ? limits.maxBytes : packetBytes);
        return {};
    }
    Dc1394Result<Dc1394PacketLimits> format7Mode3PacketLimits() override
    {
        if (auto ok = alive("packet limits"); !ok)
            return std::unexpected(ok.error());
        return limits;
    }
    Dc1394Result<std::uint32_t> readControlRegister(std::uint64_t offset) override
    {
        const std::lock_guard lock(m_mutex);
        if (!m_plugged || m_openGuid == 0)
            return std::unexpected(std::string("fake: camera gone"));
        const auto found = registers.find(offset);
        if (found == registers.end())
            return std::unexpected(std::string("fake: no register"));
        return found->second;
    }
    Dc1394Result<> writeControlRegister(std::uint64_t offset, std::uint32_t value) override
    {
        const std::lock_guard lock(m_mutex);
        if (!m_plugged || m_openGuid == 0)
            return std::unexpected(std::string("fake: camera gone"));
        m_writes.emplace_back(offset, value);
        registers[offset] = value;
        return {};
    }
    Dc1394Result<> setupCapture(std::uint32_t) override
    {
        if (auto ok = alive("capture setup"); !ok)
            return ok;
        const std::lock_guard lock(m_mutex);
        m_capturing = true;
        for (std::size_t i = 0; i < m_queue.size(); ++i)
            signal();
        return {};
    }
    Dc1394Result<> stopCapture() override
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back("capture stop");
        m_capturing = false;
        std::uint64_t count = 0;
        while (::read(m_fd, &count, sizeof count) > 0) {
        }
        return {};
    }
    int captureFileDescriptor() override
    {
        const std::lock_guard lock(m_mutex);
        return m_capturing ? m_fd : -1;
    }
    Dc1394Result<std::optional<Dc1394Frame>> dequeuePoll() override
    {
        const std::lock_guard lock(m_mutex);
        if (!m_capturing)
            return std::unexpected(std::string("fake: no capture"));
        if (!m_plugged)
            return std::unexpected(std::string("fake: camera unplugged"));
        std::uint64_t count = 0;
        const bool token = ::read(m_fd, &count, sizeof count) > 0;
        if (m_queue.empty() || !token)
            return std::optional<Dc1394Frame>{};
        m_current = std::move(m_queue.front());
        m_queue.pop_front();
        m_outstanding = true;
        Dc1394Frame frame;
        frame.image = m_current.bytes.data();
        frame.imageBytes = m_current.bytes.size();
        frame.width = m_current.width;
        frame.height = m_current.height;
        frame.timestampUs = m_current.timestampUs;
        frame.corrupt = m_current.corrupt;
        frame.handle = &m_current;
        return std::optional<Dc1394Frame>{frame};
    }
    Dc1394Result<> enqueue(const Dc1394Frame &frame) override
    {
        const std::lock_guard lock(m_mutex);
        if (frame.handle != &m_current || !m_outstanding)
            return std::unexpected(std::string("fake: enqueue of a frame not dequeued"));
        m_outstanding = false;
        return {};
    }
    Dc1394Result<> setTransmission(bool on) override
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back(on ? "transmission on" : "transmission off");
        if (on && !m_plugged)
            return std::unexpected(std::string("fake: camera gone"));
        return {};
    }

private:
    Dc1394Result<> alive(const char *call)
    {
        const std::lock_guard lock(m_mutex);
        m_calls.push_back(call);
        if (!m_plugged || m_openGuid == 0)
            return std::unexpected(std::string("fake: camera gone"));
        return {};
    }
    void signal()
    {
        const std::uint64_t one = 1;
        if (::write(m_fd, &one, sizeof one) != sizeof one)
            qFatal("fake bus: eventfd write failed");
    }

    const int m_fd;
    mutable std::mutex m_mutex;
    bool m_plugged = true;
    bool m_capturing = false;
    bool m_outstanding = false;
    std::uint64_t m_openGuid = 0;
    std::optional<Dc1394Coding> m_coding;
    std::deque<FakeFrame> m_queue;
    FakeFrame m_current;
    std::vector<std::string> m_calls;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> m_writes;
    std::vector<std::uint32_t> m_packetSizes;
};

const char kCalibration[] = "# Triclops calibration, serial 7654321\nbaseline 0.120023\nfocal 0.8134\n";
// A real Bumblebee2's factory calibration, from the shared data beside the repository (it
// states no licence, so the project does not copy it).
const QString kTriclops = STEREOAVOID_SHARED_DATA "/bumblebee2_triclops/triclops.cal";

void storeCalibration(FakeDc1394Bus &bus, const std::string &text)
{
    bus.registers[0x1FFC] = static_cast<std::uint32_t>(text.size());
    for (std::size_t i = 0; i < text.size(); i += 4) {
        std::uint32_t word = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::uint8_t byte = i + k < text.size() ? static_cast<std::uint8_t>(text[i + k]) : 0;
            word |= std::uint32_t(byte) << (24 - 8 * k);
        }
        bus.registers[0x2000 + i] = word;
    }
}

std::shared_ptr<FakeDc1394Bus> bumblebeeBus(BayerPattern pattern = BayerPattern::RGGB)
{
    auto bus = std::make_shared<FakeDc1394Bus>();
    bus->cameras = {{kGuid, 0, "Point Grey Research", "Bumblebee2 BB2-08S2C"}};
    bus->registers[0x1040] = bayerPatternRegisterValue(pattern);
    bus->registers[0x1048] = 0x80000001; // left big-endian by the last program
    bus->registers[0x884] = 0x80000000;
    storeCalibration(*bus, kCalibration);
    return bus;
}

cv::Mat mosaicOf(cv::Vec3b bgr, cv::Size size)
{
    cv::Mat mosaic(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            mosaic.at<std::uint8_t>(y, x) = (y % 2 == 0 && x % 2 == 0) ? bgr[2] : (y % 2 == 1 && x % 2 == 1) ? bgr[0] : bgr[1];
    return mosaic;
}

const cv::Vec3b kRed(0, 0, 255);
const cv::Vec3b kBlue(255, 0, 0);

// A RAW16 RGGB frame: the left camera sees red, the right one blue; right in the first byte.
FakeFrame stereoFrame(std::uint64_t timestampUs, Dc1394ImageSize size = {16, 12})
{
    const cv::Size cvSize(int(size.width), int(size.height));
    const cv::Mat right = mosaicOf(kBlue, cvSize);
    const cv::Mat left = mosaicOf(kRed, cvSize);
    FakeFrame frame;
    frame.width = size.width;
    frame.height = size.height;
    frame.timestampUs = timestampUs;
    frame.bytes.resize(right.total() * 2);
    for (std::size_t i = 0; i < right.total(); ++i) {
        frame.bytes[2 * i] = right.data[i];
        frame.bytes[2 * i + 1] = left.data[i];
    }
    return frame;
}

// Records what the camera tells its listener, from whichever thread.
struct StatusLog {
    std::mutex mutex;
    std::vector<SourceStatus> entries;

    FrameSource::StatusListener listener()
    {
        return [this](const SourceStatus &status) {
            const std::lock_guard lock(mutex);
            entries.push_back(status);
        };
    }
    std::vector<SourceState> states()
    {
        const std::lock_guard lock(mutex);
        std::vector<SourceState> out;
        for (const auto &e : entries)
            out.push_back(e.state);
        return out;
    }
    bool has(SourceState state, const std::string &words)
    {
        const std::lock_guard lock(mutex);
        return std::any_of(entries.begin(), entries.end(), [&](const SourceStatus &s) {
            return s.state == state && s.message.find(words) != std::string::npos;
        });
    }
};

// Index of the first `state` at or after `from`, or -1.
int indexOf(const std::vector<SourceState> &states, SourceState state, int from = 0)
{
    for (int i = from; i < int(states.size()); ++i)
        if (states[std::size_t(i)] == state)
            return i;
    return -1;
}

Bumblebee2Options optionsFor(std::shared_ptr<FakeDc1394Bus> bus)
{
    Bumblebee2Options options;
    options.bus = std::move(bus);
    options.initialBackoff = 20ms;
    options.maxBackoff = 80ms;
    return options;
}

bool contains(const std::string &text, const char *words)
{
    return text.find(words) != std::string::npos;
}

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
        for (std::uint64_t stamp : stamps)
            bus->push(stereoFrame(stamp));
        for (int i = 0; i < 3; ++i) {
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
        QVERIFY(indexOf(log.states(), SourceState::Searching) == 0);
        QVERIFY(indexOf(log.states(), SourceState::Streaming) == 1);
    }

    void mono()
    {
        auto bus = bumblebeeBus(BayerPattern::Mono);
        Bumblebee2Camera camera(optionsFor(bus));
        QVERIFY(camera.open());
        QVERIFY(bus->coding() == Dc1394Coding::Mono16);
        FakeFrame frame = stereoFrame(5);
        for (std::size_t i = 0; i < frame.bytes.size(); i += 2) {
            frame.bytes[i] = 40;     // right
            frame.bytes[i + 1] = 90; // left
        }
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
        if (damage == 0)
            bad.corrupt = true;
        else if (damage == 1)
            bad.width = 8;
        else
            bad.bytes.resize(bad.bytes.size() / 2);
        bus->push(bad);
        bus->push(stereoFrame(200));

        const auto first = camera.grab(1s);
        QVERIFY(!first);
        QVERIFY(first.error().kind == GrabError::Kind::Failed);
        QVERIFY2(contains(first.error().message, "corrupt frame"), first.error().message.c_str());
        QVERIFY(!bus->frameOutstanding());
        const auto second = camera.grab(1s);
        QVERIFY2(second, second ? "" : second.error().message.c_str());
        QCOMPARE(second->timestampUs, std::int64_t(200));
        QCOMPARE(second->sequence, 0LL);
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
