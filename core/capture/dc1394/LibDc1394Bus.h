#pragma once

#include "core/capture/dc1394/Dc1394Bus.h"

#include <memory>

namespace stereoavoid {

// The real IEEE-1394 bus through libdc1394 v2. The library context is created on the first
// enumeration and kept for the bus's lifetime (libdc1394 wants one per process user, not one
// per camera opened).
class LibDc1394Bus final : public Dc1394Bus
{
public:
    LibDc1394Bus();
    ~LibDc1394Bus() override;
    LibDc1394Bus(const LibDc1394Bus &) = delete;
    LibDc1394Bus &operator=(const LibDc1394Bus &) = delete;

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
    struct Handles;
    std::unique_ptr<Handles> m_handles;
};

} // namespace stereoavoid
