#include "FakeDc1394Bus.h"

#include <QtGlobal>

#include <algorithm>
#include <chrono>

#include <sys/eventfd.h>
#include <unistd.h>

namespace stereoavoid::testing {

namespace {

std::unexpected<std::string> fail(const char *why)
{
    return std::unexpected(std::string("fake: ") + why);
}

// IMAGE_DATA_FORMAT present with bit 31 set: big-endian, the left camera in the first byte.
bool leftFirst(const std::map<std::uint64_t, std::uint32_t> &registers)
{
    const auto found = registers.find(kImageDataFormatRegister);
    return found != registers.end() && (found->second & 0x80000000u) && (found->second & 0x1u);
}

} // namespace

FakeDc1394Bus::FakeDc1394Bus()
    : m_fd(::eventfd(0, EFD_SEMAPHORE | EFD_NONBLOCK | EFD_CLOEXEC))
{
}

FakeDc1394Bus::~FakeDc1394Bus()
{
    ::close(m_fd);
}

void FakeDc1394Bus::push(FakeFrame frame)
{
    const std::lock_guard lock(m_mutex);
    if (m_capturing)
        fillLocked(std::move(frame));
    else
        m_pending.push_back(std::move(frame));
}

void FakeDc1394Bus::unplug()
{
    const std::lock_guard lock(m_mutex);
    m_plugged = false;
    if (m_capturing)
        signal(); // the descriptor reports the loss, as a vanished device does
}

void FakeDc1394Bus::replug()
{
    const std::lock_guard lock(m_mutex);
    m_plugged = true;
    m_liveFeatures.reset(); // power-cycled: the features are back at their defaults
}

std::vector<std::string> FakeDc1394Bus::calls() const
{
    const std::lock_guard lock(m_mutex);
    return m_calls;
}

std::vector<std::pair<std::uint64_t, std::uint32_t>> FakeDc1394Bus::writes() const
{
    const std::lock_guard lock(m_mutex);
    return m_writes;
}

std::vector<std::uint32_t> FakeDc1394Bus::packetSizes() const
{
    const std::lock_guard lock(m_mutex);
    return m_packetSizes;
}

std::optional<Dc1394Coding> FakeDc1394Bus::coding() const
{
    const std::lock_guard lock(m_mutex);
    return m_coding;
}

std::uint64_t FakeDc1394Bus::openGuid() const
{
    const std::lock_guard lock(m_mutex);
    return m_openGuid;
}

std::size_t FakeDc1394Bus::buffersOutstanding() const
{
    const std::lock_guard lock(m_mutex);
    return std::size_t(std::count_if(m_ring.begin(), m_ring.end(), [](const Buffer &b) { return b.state == BufferState::Dequeued; }));
}

std::size_t FakeDc1394Bus::framesLostToFullRing() const
{
    const std::lock_guard lock(m_mutex);
    return m_lost;
}

std::size_t FakeDc1394Bus::captureFileDescriptorCalls() const
{
    const std::lock_guard lock(m_mutex);
    return m_fdCalls;
}

Dc1394FeatureInfo FakeDc1394Bus::featureNow(Dc1394Feature feature) const
{
    const std::lock_guard lock(m_mutex);
    const auto &table = m_liveFeatures ? *m_liveFeatures : features;
    const auto found = table.find(feature);
    return found == table.end() ? Dc1394FeatureInfo{} : found->second;
}

std::size_t FakeDc1394Bus::featureWrites() const
{
    const std::lock_guard lock(m_mutex);
    return m_featureWrites;
}

Dc1394Result<std::vector<Dc1394CameraId>> FakeDc1394Bus::enumerateCameras()
{
    const std::lock_guard lock(m_mutex);
    m_calls.push_back("enumerate");
    if (!enumerateError.empty())
        return std::unexpected(enumerateError);
    if (!m_plugged)
        return std::vector<Dc1394CameraId>{};
    return cameras;
}

Dc1394Result<> FakeDc1394Bus::openCamera(std::uint64_t guid, int)
{
    const std::lock_guard lock(m_mutex);
    m_calls.push_back("open");
    const bool known = std::any_of(cameras.begin(), cameras.end(), [&](const auto &id) { return id.guid == guid; });
    if (!m_plugged || !known)
        return fail("no such camera");
    m_openGuid = guid;
    return {};
}

void FakeDc1394Bus::closeCamera()
{
    const std::lock_guard lock(m_mutex);
    m_calls.push_back("camera free");
    m_openGuid = 0;
}

Dc1394Result<> FakeDc1394Bus::setIsoSpeed400()
{
    const std::lock_guard lock(m_mutex);
    return aliveLocked("iso 400");
}

Dc1394Result<Dc1394ImageSize> FakeDc1394Bus::format7Mode3MaxImageSize()
{
    const std::lock_guard lock(m_mutex);
    if (auto ok = aliveLocked("max size"); !ok)
        return std::unexpected(ok.error());
    return maxSize;
}

Dc1394Result<> FakeDc1394Bus::setFormat7Mode3(Dc1394Coding coding, Dc1394ImageSize size, std::uint32_t packetBytes)
{
    const std::lock_guard lock(m_mutex);
    if (auto ok = aliveLocked("format7"); !ok)
        return ok;
    if (size.width != maxSize.width || size.height != maxSize.height)
        return fail("not the full-size region");
    m_coding = coding;
    m_packetSizes.push_back(packetBytes == 0 ? limits.maxBytes : packetBytes);
    return {};
}

Dc1394Result<Dc1394PacketLimits> FakeDc1394Bus::format7Mode3PacketLimits()
{
    const std::lock_guard lock(m_mutex);
    if (auto ok = aliveLocked("packet limits"); !ok)
        return std::unexpected(ok.error());
    return limits;
}

Dc1394Result<std::uint32_t> FakeDc1394Bus::readControlRegister(std::uint64_t offset)
{
    const std::lock_guard lock(m_mutex);
    if (!m_plugged || m_openGuid == 0)
        return fail("camera gone");
    const auto found = registers.find(offset);
    if (found == registers.end())
        return fail("no register");
    return found->second;
}

Dc1394Result<> FakeDc1394Bus::writeControlRegister(std::uint64_t offset, std::uint32_t value)
{
    const std::lock_guard lock(m_mutex);
    if (!m_plugged || m_openGuid == 0)
        return fail("camera gone");
    m_writes.emplace_back(offset, value);
    if (!registersIgnoringWrites.contains(offset))
        registers[offset] = value;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setupCapture(std::uint32_t dmaBuffers)
{
    const std::lock_guard lock(m_mutex);
    if (auto ok = aliveLocked("capture setup"); !ok)
        return ok;
    m_capturing = true;
    m_ring.assign(dmaBuffers, Buffer{});
    m_filled.clear();
    while (!m_pending.empty()) {
        fillLocked(std::move(m_pending.front()));
        m_pending.pop_front();
    }
    return {};
}

Dc1394Result<> FakeDc1394Bus::stopCapture()
{
    const std::lock_guard lock(m_mutex);
    m_calls.push_back("capture stop");
    m_capturing = false;
    m_ring.clear();
    m_filled.clear();
    std::uint64_t count = 0;
    while (::read(m_fd, &count, sizeof count) > 0) {
    }
    return {};
}

int FakeDc1394Bus::captureFileDescriptor()
{
    const std::lock_guard lock(m_mutex);
    ++m_fdCalls;
    return m_capturing ? m_fd : -1;
}

Dc1394Result<std::optional<Dc1394Frame>> FakeDc1394Bus::dequeuePoll()
{
    const std::lock_guard lock(m_mutex);
    if (!m_capturing)
        return fail("no capture");
    if (!m_plugged)
        return fail("camera unplugged");
    std::uint64_t count = 0;
    const bool token = ::read(m_fd, &count, sizeof count) > 0;
    if (m_filled.empty() || !token)
        return std::optional<Dc1394Frame>{};
    Buffer &buffer = m_ring[m_filled.front()];
    m_filled.pop_front();
    buffer.state = BufferState::Dequeued;
    Dc1394Frame frame;
    frame.image = buffer.frame.bytes.data();
    frame.imageBytes = buffer.frame.bytes.size();
    frame.width = buffer.frame.width;
    frame.height = buffer.frame.height;
    frame.timestampUs = buffer.frame.timestampUs;
    frame.corrupt = buffer.frame.corrupt;
    frame.framesBehind = reportsFramesBehind ? static_cast<std::uint32_t>(m_filled.size()) : 0;
    frame.handle = &buffer;
    return std::optional<Dc1394Frame>{frame};
}

Dc1394Result<> FakeDc1394Bus::enqueue(const Dc1394Frame &frame)
{
    const std::lock_guard lock(m_mutex);
    const auto found = std::find_if(m_ring.begin(), m_ring.end(), [&](const Buffer &b) { return &b == frame.handle; });
    if (found == m_ring.end() || found->state != BufferState::Dequeued)
        return fail("enqueue of a frame not dequeued");
    found->state = BufferState::Free;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setTransmission(bool on)
{
    const std::lock_guard lock(m_mutex);
    m_calls.push_back(on ? "transmission on" : "transmission off");
    if (on && !m_plugged)
        return fail("camera gone");
    return {};
}

Dc1394Result<Dc1394FeatureInfo> FakeDc1394Bus::featureInfo(Dc1394Feature feature)
{
    const std::lock_guard lock(m_mutex);
    if (auto ok = aliveLocked("feature get"); !ok)
        return std::unexpected(ok.error());
    auto found = featureLocked(feature);
    if (!found)
        return Dc1394FeatureInfo{}; // not present
    return **found;
}

Dc1394Result<> FakeDc1394Bus::setFeaturePower(Dc1394Feature feature, bool on)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(feature);
    if (!info)
        return std::unexpected(info.error());
    if (!(*info)->switchable)
        return fail("feature cannot be switched");
    ++m_featureWrites;
    (*info)->on = on;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setFeatureAutomatic(Dc1394Feature feature, bool automatic)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(feature);
    if (!info)
        return std::unexpected(info.error());
    if (automatic ? !(*info)->hasAuto : !(*info)->hasManual)
        return fail("mode not supported");
    ++m_featureWrites;
    (*info)->automatic = automatic;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setFeatureAbsoluteControl(Dc1394Feature feature, bool on)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(feature);
    if (!info)
        return std::unexpected(info.error());
    if (!(*info)->absoluteCapable)
        return fail("no absolute control");
    ++m_featureWrites;
    (*info)->absoluteOn = on;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setFeatureValue(Dc1394Feature feature, std::uint32_t value)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(feature);
    if (!info)
        return std::unexpected(info.error());
    Dc1394FeatureInfo &f = **info;
    // A camera in automatic or absolute mode ignores a register value.
    if (f.automatic || f.absoluteOn || value < f.minimum || value > f.maximum)
        return fail("register value not taken");
    ++m_featureWrites;
    f.value = value;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setFeatureAbsoluteValue(Dc1394Feature feature, float value)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(feature);
    if (!info)
        return std::unexpected(info.error());
    Dc1394FeatureInfo &f = **info;
    if (f.automatic || !f.absoluteOn || value < f.absoluteMinimum || value > f.absoluteMaximum)
        return fail("absolute value not taken");
    ++m_featureWrites;
    f.absoluteValue = value;
    return {};
}

Dc1394Result<> FakeDc1394Bus::setWhiteBalance(std::uint32_t ubValue, std::uint32_t vrValue)
{
    const std::lock_guard lock(m_mutex);
    auto info = featureLocked(Dc1394Feature::WhiteBalance);
    if (!info)
        return std::unexpected(info.error());
    Dc1394FeatureInfo &f = **info;
    if (f.automatic || std::max(ubValue, vrValue) > f.maximum || std::min(ubValue, vrValue) < f.minimum)
        return fail("white balance not taken");
    ++m_featureWrites;
    f.value = ubValue;
    f.value2 = vrValue;
    return {};
}

Dc1394Result<> FakeDc1394Bus::aliveLocked(const char *call)
{
    m_calls.push_back(call);
    if (!m_plugged || m_openGuid == 0)
        return fail("camera gone");
    return {};
}

Dc1394Result<Dc1394FeatureInfo *> FakeDc1394Bus::featureLocked(Dc1394Feature feature)
{
    if (!m_plugged || m_openGuid == 0)
        return fail("camera gone");
    if (!m_liveFeatures)
        m_liveFeatures = features;
    const auto found = m_liveFeatures->find(feature);
    if (found == m_liveFeatures->end() || !found->second.present)
        return fail("no such feature");
    return &found->second;
}

void FakeDc1394Bus::fillLocked(FakeFrame frame)
{
    if (frame.bytes.empty() && !frame.left.empty()) {
        const bool leftInFirstByte = leftFirst(registers);
        const cv::Mat &first = leftInFirstByte ? frame.left : frame.right;
        const cv::Mat &second = leftInFirstByte ? frame.right : frame.left;
        frame.bytes.resize(first.total() * 2);
        for (std::size_t i = 0; i < first.total(); ++i) {
            frame.bytes[2 * i] = first.data[i];
            frame.bytes[2 * i + 1] = second.data[i];
        }
    }
    const auto free = std::find_if(m_ring.begin(), m_ring.end(), [](const Buffer &b) { return b.state == BufferState::Free; });
    if (free == m_ring.end()) {
        ++m_lost; // every buffer is taken: the DMA has nowhere to put it
        return;
    }
    free->frame = std::move(frame);
    free->state = BufferState::Filled;
    m_filled.push_back(std::size_t(free - m_ring.begin()));
    signal();
}

void FakeDc1394Bus::signal()
{
    const std::uint64_t one = 1;
    if (::write(m_fd, &one, sizeof one) != sizeof one)
        qFatal("fake bus: eventfd write failed");
}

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

void addBumblebee2Features(FakeDc1394Bus &bus)
{
    auto feature = [](bool automatic, std::uint32_t minimum, std::uint32_t maximum, std::uint32_t value) {
        Dc1394FeatureInfo info;
        info.present = true;
        info.hasAuto = true;
        info.hasManual = true;
        info.automatic = automatic;
        info.minimum = minimum;
        info.maximum = maximum;
        info.value = value;
        return info;
    };
    auto absolute = [](Dc1394FeatureInfo info, float minimum, float maximum, float value) {
        info.absoluteCapable = true;
        info.absoluteOn = true;
        info.absoluteMinimum = minimum;
        info.absoluteMaximum = maximum;
        info.absoluteValue = value;
        return info;
    };
    bus.features[Dc1394Feature::Exposure] = absolute(feature(true, 1, 1023, 400), -7.585f, 2.414f, 0.5f);
    bus.features[Dc1394Feature::Gain] = absolute(feature(false, 220, 1023, 300), 0.0f, 24.0f, 2.0f);
    bus.features[Dc1394Feature::Shutter] = absolute(feature(false, 1, 4095, 500), 1e-5f, 0.0666f, 0.01f);
    Dc1394FeatureInfo whiteBalance = feature(true, 0, 1023, 512);
    whiteBalance.value2 = 640;
    bus.features[Dc1394Feature::WhiteBalance] = whiteBalance;
}

std::shared_ptr<FakeDc1394Bus> bumblebeeBus(BayerPattern pattern)
{
    auto bus = std::make_shared<FakeDc1394Bus>();
    bus->cameras = {{kGuid, 0, "Point Grey Research", "Bumblebee2 BB2-08S2C"}};
    bus->registers[0x1040] = bayerPatternRegisterValue(pattern);
    bus->registers[kImageDataFormatRegister] = 0x80000001;
    bus->registers[0x884] = 0x80000000;
    storeCalibration(*bus, kCalibration);
    addBumblebee2Features(*bus);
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

FakeFrame stereoFrame(std::uint64_t timestampUs, Dc1394ImageSize size)
{
    const cv::Size cvSize(int(size.width), int(size.height));
    FakeFrame frame;
    frame.right = mosaicOf(kBlue, cvSize);
    frame.left = mosaicOf(kRed, cvSize);
    frame.width = size.width;
    frame.height = size.height;
    frame.timestampUs = timestampUs;
    return frame;
}

Bumblebee2Options optionsFor(std::shared_ptr<FakeDc1394Bus> bus)
{
    using namespace std::chrono_literals;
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

FrameSource::StatusListener StatusLog::listener()
{
    return [this](const SourceStatus &status) {
        const std::lock_guard lock(mutex);
        entries.push_back(status);
    };
}

std::vector<SourceState> StatusLog::states()
{
    const std::lock_guard lock(mutex);
    std::vector<SourceState> out;
    for (const auto &e : entries)
        out.push_back(e.state);
    return out;
}

bool StatusLog::has(SourceState state, const std::string &words)
{
    const std::lock_guard lock(mutex);
    return std::any_of(entries.begin(), entries.end(), [&](const SourceStatus &s) {
        return s.state == state && s.message.find(words) != std::string::npos;
    });
}

int indexOf(const std::vector<SourceState> &states, SourceState state, int from)
{
    for (int i = from; i < int(states.size()); ++i)
        if (states[std::size_t(i)] == state)
            return i;
    return -1;
}

} // namespace stereoavoid::testing
