#pragma once

#include "core/capture/FrameSource.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <memory>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace stereoavoid::testing {

inline constexpr std::uint64_t kImageDataFormatRegister = 0x1048;

// One frame as the simulated camera sends it: either raw bytes as given, or two 8-bit images
// (mosaics or grey) that the camera interleaves in the 16-bit byte order its IMAGE_DATA_FORMAT
// register holds when the frame reaches the ring.
struct FakeFrame {
    std::vector<std::uint8_t> bytes;
    cv::Mat left;
    cv::Mat right;
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint64_t timestampUs = 0;
    bool corrupt = false;
};

// A bus with one camera's worth of state, driven by the test: frames are pushed in, the camera
// can be unplugged and plugged back.
//
// Capture is a DMA ring of as many buffers as setupCapture() asks for, like libdc1394's: a frame
// fills a free buffer, POLL dequeues the oldest filled one first with frames_behind (or 0 when
// reportsFramesBehind is false, as juju does), and a frame that finds every buffer taken is lost.
// The descriptor is a semaphore eventfd holding one count per filled buffer, as a capture
// descriptor is readable while the ring holds a frame.
//
// Features hold their power-on state in `features`; a replug (a power cycle) restores it.
class FakeDc1394Bus final : public Dc1394Bus
{
public:
    FakeDc1394Bus();
    ~FakeDc1394Bus() override;

    // Test side, set before the camera opens.
    std::vector<Dc1394CameraId> cameras;
    std::map<std::uint64_t, std::uint32_t> registers;
    std::set<std::uint64_t> registersIgnoringWrites; // a write succeeds and changes nothing
    std::string enumerateError;
    Dc1394ImageSize maxSize{16, 12};
    Dc1394PacketLimits limits{4, 4096};
    bool reportsFramesBehind = true;
    std::map<Dc1394Feature, Dc1394FeatureInfo> features; // absent: the camera lacks it

    void push(FakeFrame frame);
    void unplug();
    void replug();

    std::vector<std::string> calls() const;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> writes() const;
    std::vector<std::uint32_t> packetSizes() const;
    std::optional<Dc1394Coding> coding() const;
    std::uint64_t openGuid() const;
    std::size_t buffersOutstanding() const; // dequeued and not yet given back
    bool frameOutstanding() const { return buffersOutstanding() > 0; }
    std::size_t framesLostToFullRing() const;
    std::size_t captureFileDescriptorCalls() const;
    Dc1394FeatureInfo featureNow(Dc1394Feature feature) const; // the camera's current state
    std::size_t featureWrites() const;

    // Bus side.
    Dc1394Result<std::vector<Dc1394CameraId>> enumerateCameras() override;
    Dc1394Result<> openCamera(std::uint64_t guid, int unit) override;
    void closeCamera() override;
    Dc1394Result<> setIsoSpeed400() override;
    Dc1394Result<Dc1394ImageSize> format7Mode3MaxImageSize() override;
    Dc1394Result<> setFormat7Mode3(Dc1394Coding coding, Dc1394ImageSize size, std::uint32_t packetBytes) override;
    Dc1394Result<Dc1394PacketLimits> format7Mode3PacketLimits() override;
    Dc1394Result<std::uint32_t> readControlRegister(std::uint64_t offset) override;
    Dc1394Result<> writeControlRegister(std::uint64_t offset, std::uint32_t value) override;
    Dc1394Result<> setupCapture(std::uint32_t dmaBuffers) override;
    Dc1394Result<> stopCapture() override;
    int captureFileDescriptor() override;
    Dc1394Result<std::optional<Dc1394Frame>> dequeuePoll() override;
    Dc1394Result<> enqueue(const Dc1394Frame &frame) override;
    Dc1394Result<> setTransmission(bool on) override;
    Dc1394Result<Dc1394FeatureInfo> featureInfo(Dc1394Feature feature) override;
    Dc1394Result<> setFeaturePower(Dc1394Feature feature, bool on) override;
    Dc1394Result<> setFeatureAutomatic(Dc1394Feature feature, bool automatic) override;
    Dc1394Result<> setFeatureAbsoluteControl(Dc1394Feature feature, bool on) override;
    Dc1394Result<> setFeatureValue(Dc1394Feature feature, std::uint32_t value) override;
    Dc1394Result<> setFeatureAbsoluteValue(Dc1394Feature feature, float value) override;
    Dc1394Result<> setWhiteBalance(std::uint32_t ubValue, std::uint32_t vrValue) override;

private:
    enum class BufferState { Free, Filled, Dequeued };
    struct Buffer {
        FakeFrame frame;
        BufferState state = BufferState::Free;
    };

    Dc1394Result<> aliveLocked(const char *call);
    Dc1394Result<Dc1394FeatureInfo *> featureLocked(Dc1394Feature feature);
    void fillLocked(FakeFrame frame);
    void signal();

    const int m_fd;
    mutable std::mutex m_mutex;
    bool m_plugged = true;
    bool m_capturing = false;
    std::uint64_t m_openGuid = 0;
    std::optional<Dc1394Coding> m_coding;
    std::deque<FakeFrame> m_pending; // pushed before capture started
    std::vector<Buffer> m_ring;
    std::deque<std::size_t> m_filled; // ring indices, oldest first
    std::size_t m_lost = 0;
    std::size_t m_fdCalls = 0;
    std::size_t m_featureWrites = 0;
    std::optional<std::map<Dc1394Feature, Dc1394FeatureInfo>> m_liveFeatures; // from `features` on first use
    std::vector<std::string> m_calls;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> m_writes;
    std::vector<std::uint32_t> m_packetSizes;
};

// A Bumblebee2 on the fake bus, as the driver's tests use it.

inline constexpr std::uint64_t kGuid = 0x00b09d0100a1b2c3ull;
inline constexpr std::uint64_t kOtherGuid = 0x00b09d0100d4e5f6ull;
inline constexpr char kCalibration[] = "# Triclops calibration, serial 7654321\nbaseline 0.120023\nfocal 0.8134\n";
inline const cv::Vec3b kRed(0, 0, 255);
inline const cv::Vec3b kBlue(255, 0, 0);

// The factory calibration text in the camera's memory (length at 0x1FFC, text from 0x2000).
void storeCalibration(FakeDc1394Bus &bus, const std::string &text);
// A BB2-08S2C's features: exposure (EV), gain (dB) and shutter (s) with absolute control, white
// balance in register units; exposure and white balance start automatic, gain and shutter manual.
void addBumblebee2Features(FakeDc1394Bus &bus);
// One Bumblebee2 with its registers (left big-endian by the last program), calibration and features.
std::shared_ptr<FakeDc1394Bus> bumblebeeBus(BayerPattern pattern = BayerPattern::RGGB);
cv::Mat mosaicOf(cv::Vec3b bgr, cv::Size size); // an RGGB mosaic of one colour
// A RAW16 RGGB frame: the left camera sees red, the right one blue, interleaved by the fake
// camera in the byte order its register 0x1048 holds.
FakeFrame stereoFrame(std::uint64_t timestampUs, Dc1394ImageSize size = {16, 12});
// Short reconnection pauses, so that the tests run quickly.
Bumblebee2Options optionsFor(std::shared_ptr<FakeDc1394Bus> bus);
bool contains(const std::string &text, const char *words);

// Records what the camera tells its listener, from whichever thread.
struct StatusLog {
    std::mutex mutex;
    std::vector<SourceStatus> entries;

    FrameSource::StatusListener listener();
    std::vector<SourceState> states();
    bool has(SourceState state, const std::string &words);
};

// Index of the first `state` at or after `from`, or -1.
int indexOf(const std::vector<SourceState> &states, SourceState state, int from = 0);

} // namespace stereoavoid::testing
