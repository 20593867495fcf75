#pragma once

#include <QLoggingCategory>

namespace stereoavoid {

// One category for the camera, its register setup and its factory calibration, so that one
// rule (stereoavoid.capture.dc1394) turns all of the driver's messages on or off.
Q_DECLARE_LOGGING_CATEGORY(lcDc1394)

} // namespace stereoavoid
