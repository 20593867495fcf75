#include "core/capture/SourceFactory.h"

#include "core/io/BundledSample.h"
#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/ImageSequenceSource.h"
#include "core/capture/ReplaySource.h"
#include "core/capture/SideBySideVideoSource.h"

#include <algorithm>
#include <charconv>
#include <filesystem>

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
    return std::make_unique<ImageSequenceSource>(std::vector<StereoPairFiles>{{left, right, name}}, "pair:" + left,
                                                 sequenceOptions(options));
}

std::expected<std::unique_ptr<FrameSource>, SourceError> openSource(const std::string &spec, const SourceOptions &options)
{
    const auto colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    const std::string argument = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
    const bool hasArgument = colon != std::string::npos;

    if (kind == "sample" && !hasArgument) {
        auto folder = BundledSample::bumblebeeFolder();
        if (!folder)
            return unavailable(folder.error());
        ImageSequenceSource::Options o = sequenceOptions(options);
        o.loop = true; // the sample plays as a loop
        if (options.framesPerSecond < 0.0)
            o.framesPerSecond = 2.0; // five still scenes: slow enough to read each one
        o.calibrationFile = *folder + "/stereo.yaml";
        auto pairs = listStereoPairs(*folder);
        if (!pairs)
            return unavailable(pairs.error());
        return opened(std::make_unique<ImageSequenceSource>(std::move(*pairs), "sample:bumblebee2", o));
    }
    if (kind == "dir" && !argument.empty())
        return opened(ImageSequenceSource::fromFolder(argument, sequenceOptions(options)));
    if (kind == "replay" && !argument.empty()) {
        ReplaySource::Options o;
        o.loop = options.loop;
        o.framesPerSecond = options.framesPerSecond;
        return opened(ReplaySource::fromFolder(argument, o));
    }
    if (kind == "video" && !argument.empty()) {
        SideBySideVideoSource::Options o;
        o.loop = options.loop;
        o.realTime = options.framesPerSecond != 0.0;
        return opened(std::unique_ptr<FrameSource>(SideBySideVideoSource::videoFile(argument, o)));
    }
    if (kind == "v4l2" && !argument.empty()) {
        int index = -1;
        const auto [end, ec] = std::from_chars(argument.data(), argument.data() + argument.size(), index);
        if (ec != std::errc() || end != argument.data() + argument.size() || index < 0)
            return badSpec("--source: 'v4l2:" + argument + "' needs a device number, as in v4l2:0 for /dev/video0");
        return opened(std::unique_ptr<FrameSource>(SideBySideVideoSource::v4l2Camera(index)));
    }
    if (kind == "dc1394") {
        Bumblebee2Options o;
        if (hasArgument) {
            o.guid = Bumblebee2Camera::parseGuid(argument);
            if (!o.guid)
                return badSpec("--source: 'dc1394:" + argument + "' needs the camera's GUID in hexadecimal, as in "
                                                                 "dc1394:00b09d0100a1b2c3");
        }
        o.swapLeftRight = options.swapLeftRight;
        o.calibrationFolder = options.calibrationFolder;
        return opened(std::unique_ptr<FrameSource>(std::make_unique<Bumblebee2Camera>(o)));
    }
    return badSpec("--source: '" + spec + "' is not a source; allowed: sample, dc1394[:GUID], v4l2:N, video:FILE, "
                                          "dir:PATH or replay:DIR");
}

} // namespace stereoavoid
