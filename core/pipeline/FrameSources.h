#pragma once

#include "core/capture/SourceFactory.h"

#include <expected>
#include <memory>
#include <string>

namespace stereoavoid {

// Every kind of source a SPEC names: capture's (sample, cameras, files, recordings; see
// core/capture/SourceFactory.h) and the simulator's (sim:COURSE). Here, above both, so that
// neither needs the other.
std::expected<std::unique_ptr<FrameSource>, SourceError> openFrameSource(const std::string &spec,
                                                                         const SourceOptions &options);
// The BadSpec check alone, opening nothing.
std::expected<void, SourceError> checkFrameSourceSpec(const std::string &spec);
bool isSimSpec(const std::string &spec);

} // namespace stereoavoid
