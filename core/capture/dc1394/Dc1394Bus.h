#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <vector>

namespace stereoavoid {

// The seam between the Bumblebee2 driver and libdc1394: exactly the libdc1394 operations the
// camera needs, in plain types, so that a test can put a simulated bus in its place. No
// <dc1394/dc1394.h> here: only LibDc1394Bus.cpp talks to the library.
//
// A bus opens at most one camera at a time; every camera call acts on that camera.

template<typename T = void>
using Dc1394Result = std::expected<T, std::string>;

// One camera unit seen on the bus (dc1394_camera_enumerate, then the camera's own strings).
struct Dc1394CameraId {
    std::uint64_t guid = 0;
    int unit = 0;
    std::string vendor;
    std::string model;
};

// The Format7 colour codings a Bumblebee2 uses for its interleaved 16-bit stereo stream.
enum class Dc1394Coding { Raw16, Mono16 };

struct Dc1394ImageSize {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
};

// dc1394_format7_get_packet_parameters: the packet size is a multiple of unitBytes, at most maxBytes.
struct Dc1394PacketLimits {
    std::uint32_t unitBytes = 0;
    std::uint32_t maxBytes = 0;
};

// A dequeued DMA buffer. The bytes belong to the bus until enqueue(): copy them out first.
struct Dc1394Frame {
    const std::uint8_t *image = nullptr;
    std::size_t imageBytes = 0; // image data only, without packet padding
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint64_t timestampUs = 0; // when the frame reached the ring buffer (unix time, microseconds)
    bool corrupt = false; // dc1394_capture_is_frame_corrupt
    // dc1394video_frame_t::frames_behind: filled buffers still waiting after this one. The juju
    // backend (every current Linux) always says 0, so only an empty POLL proves the ring drained.
    std::uint32_t framesBehind = 0;
    void *handle = nullptr; // the bus's own frame record, handed back to enqueue()
};

// The IIDC features the operator tunes (DC1394_FEATURE_EXPOSURE, _GAIN, _SHUTTER, _WHITE_BALANCE).
enum class Dc1394Feature { Exposure, Gain, Shutter, WhiteBalance };

// dc1394_feature_get: what one feature can do and where it stands now.
struct Dc1394FeatureInfo {
    bool present = false;
    bool hasAuto = false;   // DC1394_FEATURE_MODE_AUTO among its modes
    bool hasManual = false; // DC1394_FEATURE_MODE_MANUAL among its modes
    bool automatic = false; // the current mode is AUTO
    bool switchable = false; // on_off_capable: it can be powered off, and may be off
    bool on = true;
    std::uint32_t minimum = 0; // register units
    std::uint32_t maximum = 0;
    std::uint32_t value = 0;  // white balance: the U/B value
    std::uint32_t value2 = 0; // white balance only: the V/R value
    // Absolute control: a value in physical units (exposure EV, gain dB, shutter s).
    bool absoluteCapable = false;
    bool absoluteOn = false;
    float absoluteMinimum = 0.0f;
    float absoluteMaximum = 0.0f;
    float absoluteValue = 0.0f;
};

class Dc1394Bus
{
public:
    virtual ~Dc1394Bus() = default;

    // dc1394_new (once) and dc1394_camera_enumerate; each id is opened briefly for its strings.
    virtual Dc1394Result<std::vector<Dc1394CameraId>> enumerateCameras() = 0;
    // dc1394_camera_new_unit / dc1394_camera_free.
    virtual Dc1394Result<> openCamera(std::uint64_t guid, int unit) = 0;
    virtual void closeCamera() = 0;

    // dc1394_video_set_operation_mode(LEGACY) + dc1394_video_set_iso_speed(DC1394_ISO_SPEED_400).
    virtual Dc1394Result<> setIsoSpeed400() = 0;
    // dc1394_format7_get_max_image_size(FORMAT7_3).
    virtual Dc1394Result<Dc1394ImageSize> format7Mode3MaxImageSize() = 0;
    // dc1394_video_set_mode(FORMAT7_3) + dc1394_format7_set_roi at (0, 0); packetBytes 0 asks
    // for the largest packet the camera allows (DC1394_USE_MAX_AVAIL).
    virtual Dc1394Result<> setFormat7Mode3(Dc1394Coding coding, Dc1394ImageSize size, std::uint32_t packetBytes) = 0;
    // dc1394_format7_get_packet_parameters(FORMAT7_3), valid once a coding and size are set.
    virtual Dc1394Result<Dc1394PacketLimits> format7Mode3PacketLimits() = 0;

    // dc1394_get_control_register / dc1394_set_control_register: offsets from the command
    // register base, where Point Grey puts its own registers (0x1040, 0x1048, 0x1FFC, 0x2000...).
    virtual Dc1394Result<std::uint32_t> readControlRegister(std::uint64_t offset) = 0;
    virtual Dc1394Result<> writeControlRegister(std::uint64_t offset, std::uint32_t value) = 0;

    // dc1394_capture_setup(DC1394_CAPTURE_FLAGS_DEFAULT) / dc1394_capture_stop.
    virtual Dc1394Result<> setupCapture(std::uint32_t dmaBuffers) = 0;
    virtual Dc1394Result<> stopCapture() = 0;
    // dc1394_capture_get_fileno: readable when a frame is waiting; -1 without a capture.
    virtual int captureFileDescriptor() = 0;
    // dc1394_capture_dequeue(DC1394_CAPTURE_POLICY_POLL): no frame ready gives std::nullopt.
    virtual Dc1394Result<std::optional<Dc1394Frame>> dequeuePoll() = 0;
    // dc1394_capture_enqueue: gives the DMA buffer back to the ring.
    virtual Dc1394Result<> enqueue(const Dc1394Frame &frame) = 0;
    // dc1394_video_set_transmission.
    virtual Dc1394Result<> setTransmission(bool on) = 0;

    // Features of the open camera.
    virtual Dc1394Result<Dc1394FeatureInfo> featureInfo(Dc1394Feature feature) = 0;
    // dc1394_feature_set_power.
    virtual Dc1394Result<> setFeaturePower(Dc1394Feature feature, bool on) = 0;
    // dc1394_feature_set_mode(DC1394_FEATURE_MODE_AUTO or _MANUAL).
    virtual Dc1394Result<> setFeatureAutomatic(Dc1394Feature feature, bool automatic) = 0;
    // dc1394_feature_set_absolute_control: whether the camera takes absolute or register values.
    virtual Dc1394Result<> setFeatureAbsoluteControl(Dc1394Feature feature, bool on) = 0;
    // dc1394_feature_set_value, in register units (not for white balance).
    virtual Dc1394Result<> setFeatureValue(Dc1394Feature feature, std::uint32_t value) = 0;
    // dc1394_feature_set_absolute_value, in the feature's physical unit.
    virtual Dc1394Result<> setFeatureAbsoluteValue(Dc1394Feature feature, float value) = 0;
    // dc1394_feature_whitebalance_set_value.
    virtual Dc1394Result<> setWhiteBalance(std::uint32_t ubValue, std::uint32_t vrValue) = 0;
};

} // namespace stereoavoid
