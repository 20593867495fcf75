// A device read on its own thread: the consumer gets the newest frame and the count of those it
// missed, and stopping never waits for a read that blocks (a V4L2 camera that has gone quiet); a
// frame's time is its read's.
#include "core/capture/NewestFrameReader.h"

#include <QTest>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

using namespace stereoavoid;

namespace {

// A device whose reads return only when the test lets them: each permit lets one read through,
// and the frame it gives holds the read's number (1, 2, 3 ...).
class HeldDevice
{
public:
    NewestFrameReader::Read read()
    {
        return [this]() -> std::expected<cv::Mat, std::string> {
            std::unique_lock lock(m_mutex);
            m_waiting = true;
            m_changed.wait(lock, [this] { return m_permits > 0 || m_failWith; });
            m_waiting = false;
            if (m_failWith)
                return std::unexpected(*m_failWith);
            --m_permits;
            ++m_reads;
            return cv::Mat(1, 2, CV_8UC1, cv::Scalar(m_reads));
        };
    }
    NewestFrameReader::Release release()
    {
        return [this] { m_released = true; };
    }
    void permit(int reads)
    {
        const std::lock_guard lock(m_mutex);
        m_permits += reads;
        m_changed.notify_all();
    }
    void fail(std::string message)
    {
        const std::lock_guard lock(m_mutex);
        m_failWith = std::move(message);
        m_changed.notify_all();
    }
    bool waitingInRead()
    {
        const std::lock_guard lock(m_mutex);
        return m_waiting && m_permits == 0;
    }
    bool released() const { return m_released; }

private:
    std::mutex m_mutex;
    std::condition_variable m_changed;
    int m_permits = 0;
    int m_reads = 0;
    bool m_waiting = false;
    std::optional<std::string> m_failWith;
    std::atomic<bool> m_released{false};
};

int frameNumber(const cv::Mat &frame)
{
    return frame.empty() ? -1 : frame.at<unsigned char>(0, 0);
}

} // namespace

class TestNewestFrameReader : public QObject
{
    Q_OBJECT

private slots:
    void slowConsumerGetsTheNewestFrame()
    {
        auto device = std::make_shared<HeldDevice>();
        NewestFrameReader reader(device->read(), device->release());
        device->permit(3);
        QTRY_COMPARE(reader.framesRead(), 3LL);
        const NewestFrameReader::Result result = reader.waitForNewest(std::chrono::seconds(5));
        QCOMPARE(result.kind, NewestFrameReader::Result::Kind::Frame);
        QCOMPARE(frameNumber(result.frame), 3);
        QCOMPARE(reader.framesSkipped(), 2LL);

        // Taken: the next wait has nothing until the device reads again.
        QTRY_VERIFY(device->waitingInRead());
        QCOMPARE(reader.waitForNewest(std::chrono::milliseconds(20)).kind, NewestFrameReader::Result::Kind::Timeout);
        device->permit(1);
        const NewestFrameReader::Result next = reader.waitForNewest(std::chrono::seconds(5));
        QCOMPARE(frameNumber(next.frame), 4);
        QCOMPARE(reader.framesSkipped(), 2LL);
        reader.stop();
        device->permit(1); // lets the thread end
        QTRY_VERIFY(device->released());
    }

    void aFrameIsTimedWhenReadNotWhenTaken()
    {
        const auto systemUs = [] {
            return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count();
        };
        auto device = std::make_shared<HeldDevice>();
        NewestFrameReader reader(device->read(), device->release());
        const std::int64_t beforeRead = systemUs();
        device->permit(1);
        QTRY_COMPARE(reader.framesRead(), 1LL);
        const std::int64_t beforeTaken = systemUs(); // the frame has waited here since its read
        const NewestFrameReader::Result result = reader.waitForNewest(std::chrono::seconds(5));
        QCOMPARE(result.kind, NewestFrameReader::Result::Kind::Frame);
        QVERIFY(result.readAtUs >= beforeRead);
        QVERIFY(result.readAtUs <= beforeTaken);
        reader.stop();
        device->permit(1);
        QTRY_VERIFY(device->released());
    }

    void stopEndsAWaitWhileTheReadStillBlocks()
    {
        auto device = std::make_shared<HeldDevice>();
        NewestFrameReader reader(device->read(), device->release());
        QTRY_VERIFY(device->waitingInRead());
        std::atomic<int> kind{-1};
        std::thread consumer([&] {
            // An hour: only stop() can end this wait.
            kind = static_cast<int>(reader.waitForNewest(std::chrono::hours(1)).kind);
        });
        QTest::qWait(20);
        QCOMPARE(kind.load(), -1);
        reader.stop();
        consumer.join();
        QCOMPARE(kind.load(), static_cast<int>(NewestFrameReader::Result::Kind::Stopped));
        // The device was not waited for: its read is still under way and it is not yet released.
        QVERIFY(device->waitingInRead());
        QVERIFY(!device->released());
        device->permit(1);
        QTRY_VERIFY(device->released());
    }

    void destroyingDoesNotWaitForTheDevice()
    {
        auto device = std::make_shared<HeldDevice>();
        auto reader = std::make_unique<NewestFrameReader>(device->read(), device->release());
        QTRY_VERIFY(device->waitingInRead());
        reader.reset();
        QVERIFY(device->waitingInRead());
        QVERIFY(!device->released());
        device->permit(1);
        QTRY_VERIFY(device->released());
    }

    void aFailedReadIsReportedAndReleasesTheDevice()
    {
        auto device = std::make_shared<HeldDevice>();
        NewestFrameReader reader(device->read(), device->release());
        device->fail("v4l2:0: no frame from the camera");
        const NewestFrameReader::Result result = reader.waitForNewest(std::chrono::seconds(5));
        QCOMPARE(result.kind, NewestFrameReader::Result::Kind::Failed);
        QCOMPARE(QString::fromStdString(result.error), QStringLiteral("v4l2:0: no frame from the camera"));
        QTRY_VERIFY(device->released());
        // The error stays: a later wait reports it again rather than a timeout.
        QCOMPARE(reader.waitForNewest(std::chrono::milliseconds(1)).kind, NewestFrameReader::Result::Kind::Failed);
    }
};

QTEST_GUILESS_MAIN(TestNewestFrameReader)
#include "tst_newestframereader.moc"
