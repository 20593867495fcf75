#include "core/capture/dc1394/LibDc1394Bus.h"

#include <dc1394/dc1394.h>

#include <cstdio>

namespace stereoavoid {

namespace {

std::string describe(const char *what, dc1394error_t error)
{
    return std::string("dc1394: ") + what + ": " + dc1394_error_get_string(error);
}

Dc1394Result<> check(const char *what, dc1394error_t error)
{
    if (error != DC1394_SUCCESS)
        return std::unexpected(describe(what, error));
    return {};
}

dc1394color_coding_t toLibCoding(Dc1394Coding coding)
{
    return coding == Dc1394Coding::Raw16 ? DC1394_COLOR_CODING_RAW16 : DC1394_COLOR_CODING_MONO16;
}

std::string notOpen()
{
    return "dc1394: no camera open";
}

dc1394feature_t toLibFeature(Dc1394Feature feature)
{
    switch (feature) {
    case Dc1394Feature::Exposure: return DC1394_FEATURE_EXPOSURE;
    case Dc1394Feature::Gain: return DC1394_FEATURE_GAIN;
    case Dc1394Feature::Shutter: return DC1394_FEATURE_SHUTTER;
    case Dc1394Feature::WhiteBalance: return DC1394_FEATURE_WHITE_BALANCE;
    }
    return DC1394_FEATURE_EXPOSURE;
}

std::string featureCall(const char *what, Dc1394Feature feature)
{
    return std::string(what) + " " + dc1394_feature_get_string(toLibFeature(feature)) + " failed";
}

} // namespace

struct LibDc1394Bus::Handles {
    dc1394_t *context = nullptr;
    dc1394camera_t *camera = nullptr;
    bool capturing = false;
};

LibDc1394Bus::LibDc1394Bus()
    : m_handles(std::make_unique<Handles>())
{
}

LibDc1394Bus::~LibDc1394Bus()
{
    closeCamera();
    if (m_handles->context)
        dc1394_free(m_handles->context);
}

Dc1394Result<std::vector<Dc1394CameraId>> LibDc1394Bus::enumerateCameras()
{
    if (!m_handles->context) {
        // dc1394_new fails when no platform backend can start, typically without /dev/fw*.
        m_handles->context = dc1394_new();
        if (!m_handles->context)
            return std::unexpected(std::string("libdc1394 could not start (no IEEE-1394 controller: /dev/fw* missing or unreadable)"));
    }
    dc1394camera_list_t *list = nullptr;
    const dc1394error_t error = dc1394_camera_enumerate(m_handles->context, &list);
    if (error != DC1394_SUCCESS) {
        if (list)
            dc1394_camera_free_list(list);
        return std::unexpected(describe("enumerating cameras failed", error));
    }
    std::vector<Dc1394CameraId> cameras;
    if (list) {
        for (std::uint32_t i = 0; i < list->num; ++i) {
            Dc1394CameraId id;
            id.guid = list->ids[i].guid;
            id.unit = list->ids[i].unit;
            // The vendor and model strings live in the camera record only. Skip the currently
            // open camera: a second handle on it would disturb its capture.
            if (m_handles->camera && m_handles->camera->guid == id.guid) {
                id.vendor = m_handles->camera->vendor ? m_handles->camera->vendor : "";
                id.model = m_handles->camera->model ? m_handles->camera->model : "";
            } else if (dc1394camera_t *camera = dc1394_camera_new_unit(m_handles->context, id.guid, id.unit)) {
                id.vendor = camera->vendor ? camera->vendor : "";
                id.model = camera->model ? camera->model : "";
                dc1394_camera_free(camera);
            }
            cameras.push_back(std::move(id));
        }
        dc1394_camera_free_list(list);
    }
    return cameras;
}

Dc1394Result<> LibDc1394Bus::openCamera(std::uint64_t guid, int unit)
{
    closeCamera();
    if (!m_handles->context)
        return std::unexpected(std::string("dc1394: the bus was not enumerated"));
    m_handles->camera = dc1394_camera_new_unit(m_handles->context, guid, unit);
    if (!m_handles->camera) {
        char text[32];
        std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(guid));
        return std::unexpected(std::string("dc1394: could not open camera ") + text);
    }
    return {};
}

void LibDc1394Bus::closeCamera()
{
    if (!m_handles->camera)
        return;
    if (m_handles->capturing) {
        dc1394_video_set_transmission(m_handles->camera, DC1394_OFF);
        dc1394_capture_stop(m_handles->camera);
        m_handles->capturing = false;
    }
    dc1394_camera_free(m_handles->camera);
    m_handles->camera = nullptr;
}

Dc1394Result<> LibDc1394Bus::setIsoSpeed400()
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    // The Bumblebee2 is a 1394a camera: legacy mode, 400 Mb/s. A camera without 1394b support
    // may refuse the operation-mode call; the speed is what matters.
    dc1394_video_set_operation_mode(m_handles->camera, DC1394_OPERATION_MODE_LEGACY);
    return check("setting ISO speed 400 failed", dc1394_video_set_iso_speed(m_handles->camera, DC1394_ISO_SPEED_400));
}

Dc1394Result<Dc1394ImageSize> LibDc1394Bus::format7Mode3MaxImageSize()
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    Dc1394ImageSize size;
    const dc1394error_t error =
        dc1394_format7_get_max_image_size(m_handles->camera, DC1394_VIDEO_MODE_FORMAT7_3, &size.width, &size.height);
    if (error != DC1394_SUCCESS)
        return std::unexpected(describe("reading the Format7 mode 3 maximum image size failed", error));
    return size;
}

Dc1394Result<> LibDc1394Bus::setFormat7Mode3(Dc1394Coding coding, Dc1394ImageSize size, std::uint32_t packetBytes)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    if (auto ok = check("selecting Format7 mode 3 failed", dc1394_video_set_mode(m_handles->camera, DC1394_VIDEO_MODE_FORMAT7_3)); !ok)
        return ok;
    const std::int32_t packet = packetBytes == 0 ? DC1394_USE_MAX_AVAIL : static_cast<std::int32_t>(packetBytes);
    return check("setting the Format7 mode 3 region failed",
                 dc1394_format7_set_roi(m_handles->camera, DC1394_VIDEO_MODE_FORMAT7_3, toLibCoding(coding), packet, 0, 0,
                                        static_cast<std::int32_t>(size.width), static_cast<std::int32_t>(size.height)));
}

Dc1394Result<Dc1394PacketLimits> LibDc1394Bus::format7Mode3PacketLimits()
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    Dc1394PacketLimits limits;
    const dc1394error_t error = dc1394_format7_get_packet_parameters(m_handles->camera, DC1394_VIDEO_MODE_FORMAT7_3,
                                                                     &limits.unitBytes, &limits.maxBytes);
    if (error != DC1394_SUCCESS)
        return std::unexpected(describe("reading the Format7 packet parameters failed", error));
    return limits;
}

Dc1394Result<std::uint32_t> LibDc1394Bus::readControlRegister(std::uint64_t offset)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    std::uint32_t value = 0;
    const dc1394error_t error = dc1394_get_control_register(m_handles->camera, offset, &value);
    if (error != DC1394_SUCCESS) {
        char text[64];
        std::snprintf(text, sizeof text, "reading register 0x%llx failed", static_cast<unsigned long long>(offset));
        return std::unexpected(describe(text, error));
    }
    return value;
}

Dc1394Result<> LibDc1394Bus::writeControlRegister(std::uint64_t offset, std::uint32_t value)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    const dc1394error_t error = dc1394_set_control_register(m_handles->camera, offset, value);
    if (error != DC1394_SUCCESS) {
        char text[64];
        std::snprintf(text, sizeof text, "writing register 0x%llx failed", static_cast<unsigned long long>(offset));
        return std::unexpected(describe(text, error));
    }
    return {};
}

Dc1394Result<> LibDc1394Bus::setupCapture(std::uint32_t dmaBuffers)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    if (auto ok = check("capture setup failed", dc1394_capture_setup(m_handles->camera, dmaBuffers, DC1394_CAPTURE_FLAGS_DEFAULT)); !ok)
        return ok;
    m_handles->capturing = true;
    return {};
}

Dc1394Result<> LibDc1394Bus::stopCapture()
{
    if (!m_handles->camera || !m_handles->capturing)
        return {};
    m_handles->capturing = false;
    return check("stopping the capture failed", dc1394_capture_stop(m_handles->camera));
}

int LibDc1394Bus::captureFileDescriptor()
{
    if (!m_handles->camera || !m_handles->capturing)
        return -1;
    return dc1394_capture_get_fileno(m_handles->camera);
}

Dc1394Result<std::optional<Dc1394Frame>> LibDc1394Bus::dequeuePoll()
{
    if (!m_handles->camera || !m_handles->capturing)
        return std::unexpected(std::string("dc1394: no capture running"));
    dc1394video_frame_t *frame = nullptr;
    const dc1394error_t error = dc1394_capture_dequeue(m_handles->camera, DC1394_CAPTURE_POLICY_POLL, &frame);
    if (error != DC1394_SUCCESS)
        return std::unexpected(describe("dequeuing a frame failed", error));
    if (!frame)
        return std::optional<Dc1394Frame>{};
    Dc1394Frame out;
    out.image = frame->image;
    out.imageBytes = frame->image_bytes;
    out.width = frame->size[0];
    out.height = frame->size[1];
    out.timestampUs = frame->timestamp;
    out.corrupt = dc1394_capture_is_frame_corrupt(m_handles->camera, frame) == DC1394_TRUE;
    out.framesBehind = frame->frames_behind;
    out.handle = frame;
    return std::optional<Dc1394Frame>{out};
}

Dc1394Result<> LibDc1394Bus::enqueue(const Dc1394Frame &frame)
{
    if (!m_handles->camera || !m_handles->capturing || !frame.handle)
        return std::unexpected(std::string("dc1394: no capture running"));
    return check("enqueuing a frame failed",
                 dc1394_capture_enqueue(m_handles->camera, static_cast<dc1394video_frame_t *>(frame.handle)));
}

Dc1394Result<> LibDc1394Bus::setTransmission(bool on)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(on ? "starting transmission failed" : "stopping transmission failed",
                 dc1394_video_set_transmission(m_handles->camera, on ? DC1394_ON : DC1394_OFF));
}

Dc1394Result<Dc1394FeatureInfo> LibDc1394Bus::featureInfo(Dc1394Feature feature)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    // dc1394_feature_get reads presence, modes, boundaries, the value (both halves for white
    // balance) and, when the feature has them, the absolute boundaries, value and switch.
    dc1394feature_info_t info{};
    info.id = toLibFeature(feature);
    const dc1394error_t error = dc1394_feature_get(m_handles->camera, &info);
    if (error != DC1394_SUCCESS)
        return std::unexpected(describe(featureCall("reading", feature).c_str(), error));
    Dc1394FeatureInfo out;
    out.present = info.available == DC1394_TRUE;
    if (!out.present)
        return out;
    for (std::uint32_t i = 0; i < info.modes.num && i < DC1394_FEATURE_MODE_NUM; ++i) {
        out.hasAuto = out.hasAuto || info.modes.modes[i] == DC1394_FEATURE_MODE_AUTO;
        out.hasManual = out.hasManual || info.modes.modes[i] == DC1394_FEATURE_MODE_MANUAL;
    }
    out.automatic = info.current_mode == DC1394_FEATURE_MODE_AUTO;
    out.switchable = info.on_off_capable == DC1394_TRUE;
    out.on = !out.switchable || info.is_on == DC1394_ON;
    out.minimum = info.min;
    out.maximum = info.max;
    if (feature == Dc1394Feature::WhiteBalance) {
        out.value = info.BU_value;
        out.value2 = info.RV_value;
    } else {
        out.value = info.value;
    }
    out.absoluteCapable = info.absolute_capable == DC1394_TRUE;
    if (out.absoluteCapable) {
        out.absoluteOn = info.abs_control == DC1394_ON;
        out.absoluteMinimum = info.abs_min;
        out.absoluteMaximum = info.abs_max;
        out.absoluteValue = info.abs_value;
    }
    return out;
}

Dc1394Result<> LibDc1394Bus::setFeaturePower(Dc1394Feature feature, bool on)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(featureCall(on ? "switching on" : "switching off", feature).c_str(),
                 dc1394_feature_set_power(m_handles->camera, toLibFeature(feature), on ? DC1394_ON : DC1394_OFF));
}

Dc1394Result<> LibDc1394Bus::setFeatureAutomatic(Dc1394Feature feature, bool automatic)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(featureCall(automatic ? "setting auto mode of" : "setting manual mode of", feature).c_str(),
                 dc1394_feature_set_mode(m_handles->camera, toLibFeature(feature),
                                         automatic ? DC1394_FEATURE_MODE_AUTO : DC1394_FEATURE_MODE_MANUAL));
}

Dc1394Result<> LibDc1394Bus::setFeatureAbsoluteControl(Dc1394Feature feature, bool on)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(featureCall("switching absolute control of", feature).c_str(),
                 dc1394_feature_set_absolute_control(m_handles->camera, toLibFeature(feature), on ? DC1394_ON : DC1394_OFF));
}

Dc1394Result<> LibDc1394Bus::setFeatureValue(Dc1394Feature feature, std::uint32_t value)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(featureCall("setting", feature).c_str(), dc1394_feature_set_value(m_handles->camera, toLibFeature(feature), value));
}

Dc1394Result<> LibDc1394Bus::setFeatureAbsoluteValue(Dc1394Feature feature, float value)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check(featureCall("setting the absolute value of", feature).c_str(),
                 dc1394_feature_set_absolute_value(m_handles->camera, toLibFeature(feature), value));
}

Dc1394Result<> LibDc1394Bus::setWhiteBalance(std::uint32_t ubValue, std::uint32_t vrValue)
{
    if (!m_handles->camera)
        return std::unexpected(notOpen());
    return check("setting White Balance failed", dc1394_feature_whitebalance_set_value(m_handles->camera, ubValue, vrValue));
}

} // namespace stereoavoid
