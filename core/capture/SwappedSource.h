#pragma once

#include "core/capture/FrameSource.h"

#include <memory>

namespace stereoavoid {

// Another source with its left and right images exchanged (--swap-left-right): for cameras and
// videos wired the other way round. The Bumblebee2 swaps in its own de-interlacing instead.
class SwappedSource : public FrameSource
{
public:
    explicit SwappedSource(std::unique_ptr<FrameSource> inner);

    std::string description() const override;
    bool isLive() const override { return m_inner->isLive(); }
    std::string calibrationFile() const override { return m_inner->calibrationFile(); }
    CameraControls *cameraControls() override { return m_inner->cameraControls(); }
    long long framesSkipped() const override { return m_inner->framesSkipped(); }

protected:
    std::expected<void, std::string> openDevice() override;
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds timeout) override;
    void closeDevice() override;

private:
    std::unique_ptr<FrameSource> m_inner;
};

} // namespace stereoavoid
