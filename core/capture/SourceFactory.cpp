#include "core/capture/SourceFactory.h"

#include "core/io/BundledSample.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/ImageSequenceSource.h"
#include "core/capture/ReplaySource.h"
#include "core/capture/SideBySideVideoSource.h"
#include "core/capture/SwappedSource.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <optional>

namespace stereoavoid {

namespace {

std::unexpected<SourceError> badSpec(const std::string &message)
{
    return std::unexpected(SourceError{SourceError::Kind::BadSpec, message});
}

std::unexpected<SourceError> unavailable(const std::string &message)
{
    return std::unexpected(SourceError{SourceError::Kind::Unavailable, message});
}

std::expected<std::unique_ptr<FrameSource>, SourceError> opened(std::unique_ptr<FrameSource> source)
{
    if (auto result = source->open(); !result)
        return unavailable(result.error());
    return source;
}

template <typename T>
std::expected<std::unique_ptr<FrameSource>, SourceError> opened(std::expected<std::unique_ptr<T>, std::string> source)
{
    if (!source)
        return unavailable(source.error());
    return opened(std::unique_ptr<FrameSource>(std::move(*source)));
}

ImageSequenceSource::Options sequenceOptions(const SourceOptions &options)
{
    ImageSequenceSource::Options o;
    o.loop = options.loop;
    o.framesPerSecond = std::max(options.framesPerSecond, 0.0);
    return o;
}

} // namespace

std::unique_ptr<FrameSource> pairSource(const std::string &left, const std::string &right, const SourceOptions &options)
{
    const std::string name = std::filesystem::path(left).stem().string();
    std::unique_ptr<FrameSource> pair = std::make_unique<ImageSequenceSource>(
        std::vector<StereoPairFiles>{{left, right, name}}, "pair:" + left, sequenceOptions(options));
    if (options.swapLeftRight)
        return std::make_unique<SwappedSource>(std::move(pair));
    return pair;
}

std::expected<std::unique_ptr<FrameSource>, SourceError> openPairSource(const std::string &left, const std::string &right,
                                                                        const SourceOptions &options)
{
    return opened(pairSource(left, right, options));
}

namespace {

struct SpecParts {
    std::string kind;
    std::string argument;
    bool hasArgument = false;
};

SpecParts splitSpec(const std::string &spec)
{
    const auto colon = spec.find(':');
    return {spec.substr(0, colon), colon == std::string::npos ? std::string() : spec.substr(colon + 1),
            colon != std::string::npos};
}

std::optional<int> v4l2Index(const std::string &argument)
{
    int index = -1;
    const auto [end, ec] = std::from_chars(argument.data(), argument.data() + argument.size(), index);
    if (ec != std::errc() || end != argument.data() + argument.size() || index < 0)
        return std::nullopt;
    return index;
}

// After checkSourceSpec: the spec is well formed.
std::expected<std::unique_ptr<FrameSource>, SourceError> openUnswapped(const std::string &spec,
                                                                       const SourceOptions &options)
{
    const auto [kind, argument, hasArgument] = splitSpec(spec);
    if (kind == "sample") {
        auto folder = BundledSample::bumblebeeFolder();
        if (!folder)
            return unavailable(folder.error());
        ImageSequenceSource::Options o = sequenceOptions(options);
        o.loop = true; // the sample plays as a loop
        if (options.framesPerSecond < 0.0)
            o.framesPerSecond = 4.0; // slow enough to read each scene, fast enough for the 500 ms watchdog
        o.calibrationFile = *folder + "/stereo.yaml";
        auto pairs = listStereoPairs(*folder);
        if (!pairs)
            return unavailable(pairs.error());
        return opened(std::make_unique<ImageSequenceSource>(std::move(*pairs), "sample:bumblebee2", o));
    }
    if (kind == "dir")
        return opened(ImageSequenceSource::fromFolder(argument, sequenceOptions(options)));
    if (kind == "replay") {
        ReplaySource::Options o;
        o.loop = options.loop;
        o.framesPerSecond = options.framesPerSecond;
        return opened(ReplaySource::fromFolder(argument, o));
    }
    if (kind == "video") {
        SideBySideVideoSource::Options o;
        o.loop = options.loop;
        o.realTime = options.framesPerSecond != 0.0;
        return opened(std::unique_ptr<FrameSource>(SideBySideVideoSource::videoFile(argument, o)));
    }
    if (kind == "v4l2")
        return opened(std::unique_ptr<FrameSource>(SideBySideVideoSource::v4l2Camera(*v4l2Index(argument))));
    Bumblebee2Options o; // dc1394
    if (hasArgument)
        o.guid = Bumblebee2Camera::parseGuid(argument);
    o.swapLeftRight = options.swapLeftRight; // in its de-interlacing: see openSource
    o.calibrationFolder = options.calibrationFolder;
    return opened(std::unique_ptr<FrameSource>(std::make_unique<Bumblebee2Camera>(o)));
}

// Opened, with the swap, and no camera settings applied yet.
std::expected<std::unique_ptr<FrameSource>, SourceError> openSwapped(const std::string &spec, const SourceOptions &options)
{
    const bool swapHere = options.swapLeftRight && spec.substr(0, spec.find(':')) != "dc1394";
    SourceOptions inner = options;
    inner.swapLeftRight = inner.swapLeftRight && !swapHere;
    auto source = openUnswapped(spec, inner);
    if (!source || !swapHere)
        return source;
    return opened(std::make_unique<SwappedSource>(std::move(*source))); // returned open, like the others
}

} // namespace

std::expected<void, SourceError> checkSourceSpec(const std::string &spec)
{
    const auto [kind, argument, hasArgument] = splitSpec(spec);
    if (kind == "sample" && !hasArgument)
        return {};
    if ((kind == "dir" || kind == "replay" || kind == "video") && !argument.empty())
        return {};
    if (kind == "v4l2" && !argument.empty()) {
        if (!v4l2Index(argument))
            return badSpec("--source: 'v4l2:" + argument + "' needs a device number, as in v4l2:0 for /dev/video0");
        return {};
    }
    if (kind == "dc1394") {
        if (hasArgument && !Bumblebee2Camera::parseGuid(argument))
            return badSpec("--source: 'dc1394:" + argument + "' needs the camera's GUID in hexadecimal, as in "
                                                             "dc1394:00b09d0100a1b2c3");
        return {};
    }
    return badSpec("--source: '" + spec + "' is not a source; allowed: sample, dc1394[:GUID], v4l2:N, video:FILE, "
                                          "dir:PATH, replay:DIR or sim:COURSE");
}

SourceError noCameraControls(const std::string &what, const CameraSettings &camera)
{
    std::string option = "--exposure";
    for (const CameraFeature feature : kCameraFeatures) {
        if (camera[feature]) {
            option = "--" + std::string(toString(feature));
            break;
        }
    }
    return {SourceError::Kind::BadSpec, option + ": " + what + " has no camera controls (only dc1394 and v4l2 cameras have)"};
}

std::expected<void, SourceError> checkCameraSettings(const std::string &spec, const CameraSettings &camera)
{
    if (camera.empty())
        return {};
    const std::string kind = splitSpec(spec).kind;
    if (kind == "dc1394" || kind == "v4l2")
        return {};
    return std::unexpected(noCameraControls(spec, camera));
}

std::expected<std::unique_ptr<FrameSource>, SourceError> openSource(const std::string &spec, const SourceOptions &options)
{
    if (auto checked = checkSourceSpec(spec); !checked)
        return std::unexpected(checked.error());
    if (auto checked = checkCameraSettings(spec, options.camera); !checked)
        return std::unexpected(checked.error());
    auto source = openSwapped(spec, options);
    if (!source || options.camera.empty())
        return source;
    CameraControls *controls = (*source)->cameraControls();
    const std::expected<void, std::string> applied =
        controls ? applyCameraSettings(*controls, options.camera)
                 : std::unexpected(noCameraControls((*source)->description(), options.camera).message);
    if (!applied) {
        (*source)->close();
        return badSpec(applied.error());
    }
    return source;
}

} // namespace stereoavoid
