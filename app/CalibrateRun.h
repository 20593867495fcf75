#pragma once

#include <QString>
#include <QTextStream>

namespace stereoavoid {

struct CalibrateOptions {
    QString folder;     // --calibrate DIR
    QString board;      // --board COLSxROWS (inner corners, as OpenCV counts them)
    double square = 0;  // --square METRES
    QString output;     // --output FILE (OpenCV FileStorage YAML)
    QString rosOutput;  // --ros-output DIR: left.yaml and right.yaml as ROS camera_info
};

// stereo-avoid --calibrate: calibrates from chessboard pairs, prints what it used and the
// errors, writes the calibration. Returns the exit status.
int runCalibration(const CalibrateOptions &options, QTextStream &out, QTextStream &err);

} // namespace stereoavoid
