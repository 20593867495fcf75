#pragma once

#include "core/decision/GroundFit.h"
#include "core/decision/MapHealth.h"
#include "core/io/FrameReport.h"
#include "core/settings/Settings.h"
#include "core/stereo/StereoProcessor.h"
#include "core/capture/FrameSource.h"

#include <expected>
#include <optional>
#include <string>

namespace stereoavoid {

// Everything one processed frame gives its consumers.
struct FrameResult {
    FrameReport report;
    cv::Mat reference;      // the rectified left image as matched: at the processed size, grey for block matching
    cv::Mat rectifiedRight;
    RectifiedView view;     // the full-size rectified left image for display, made by view.image() on request
    cv::Mat rawLeft;        // the pair as captured (shared, not copied): calibration needs it raw
    cv::Mat rawRight;
    DisparityMap disparity;   // the matcher's raw map
    DisparityMap decisionMap; // the map the decisions used: the raw map after the fill of SPEC 4d
    DisparityMap groundTruth; // a simulated frame's exact map at the processed size; else empty
    std::optional<FloorGeometry> floorGeometry; // of the calibration at the processed size, when calibrated
    std::optional<CameraMount> sourceMount;     // the mount the source knows (a simulated camera's)
    std::int64_t captureTimestampUs = 0;
};

// The processing stage of one frame: rectify, match, statistics, decisions.
class FrameAnalyzer
{
public:
    // Applies the matcher parameters and the downscale factor (validated) and keeps the decision
    // parameters.
    std::expected<void, std::string> setSettings(const Settings &settings);
    const Settings &settings() const { return m_settings; }
    void setCalibration(std::optional<StereoCalibration> calibration);
    const std::optional<StereoCalibration> &calibration() const { return m_processor.calibration(); }

    std::expected<FrameResult, std::string> analyze(const CapturedPair &pair);
    // The decision step alone, on a result's disparity map: for tuning T, r, method, band and
    // policy without a new frame.
    FrameResult decideAgain(const FrameResult &previous, const DecisionParameters &parameters) const;
    // Another source: a poor map of the old one, or the floor it saw, says nothing about the new one.
    void resetHealth()
    {
        m_health.reset();
        m_groundTracker.reset();
    }
    // The mount the source knows (a simulated camera's), used where the settings give none.
    void setSourceMount(std::optional<CameraMount> mount) { m_sourceMount = mount; }

private:
    // Off, model or fit for one map; `previous` holds the fit of analyze() when there was one.
    GroundOutcome groundFor(const FrameResult &previous, const DecisionParameters &parameters) const;

    // The decision map's pixels, each reused once no result holds it any more: a fresh map costs a
    // page fault per 4 KB, about 6 ms a frame at 640x480 on a virtual machine. decideAgain runs
    // on the analyzer's own thread only.
    cv::Mat1f decisionPixels(cv::Size size) const;

    mutable std::vector<cv::Mat1f> m_decisionPixels;
    Settings m_settings;
    StereoProcessor m_processor;
    MapHealth m_health;
    std::optional<CameraMount> m_sourceMount;
    GroundTracker m_groundTracker;
    std::optional<CameraMount> m_trackedMount; // the given mount the tracker's estimate started from
};

} // namespace stereoavoid
