#include "core/pipeline/FrameSources.h"

#include "core/sim/BundledCourses.h"
#include "core/sim/SimSource.h"

namespace stereoavoid {

namespace {

constexpr std::string_view kSim = "sim:";

} // namespace

bool isSimSpec(const std::string &spec)
{
    return spec.starts_with(kSim);
}

std::expected<void, SourceError> checkFrameSourceSpec(const std::string &spec)
{
    if (isSimSpec(spec))
        return checkCourseName(spec.substr(kSim.size()));
    return checkSourceSpec(spec);
}

std::expected<std::unique_ptr<FrameSource>, SourceError> openFrameSource(const std::string &spec,
                                                                         const SourceOptions &options)
{
    if (!isSimSpec(spec))
        return openSource(spec, options);
    if (!options.camera.empty())
        return std::unexpected(noCameraControls(spec, options.camera));
    if (options.swapLeftRight)
        return std::unexpected(SourceError{SourceError::Kind::BadSpec,
                                           "--swap-left-right: " + spec + " renders its pair the right way round"});
    auto course = loadCourse(spec.substr(kSim.size()));
    if (!course)
        return std::unexpected(course.error());
    SimSource::Options o;
    o.paced = options.framesPerSecond != 0.0;
    o.calibrationFolder = options.calibrationFolder;
    auto source = std::make_unique<SimSource>(std::move(*course), o);
    if (auto opened = source->open(); !opened)
        return std::unexpected(SourceError{SourceError::Kind::Unavailable, opened.error()});
    return std::unique_ptr<FrameSource>(std::move(source));
}

} // namespace stereoavoid
