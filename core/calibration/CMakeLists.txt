# calibration: the stereo camera model, the chessboard calibrator, one file per calibration
# format, and Point Grey's Triclops factory file in triclops/.
stereoavoid_add_module(calibration
    SOURCES
        StereoCalibration.h StereoCalibration.cpp
        StereoCalibrator.h StereoCalibrator.cpp
        CalibrationReader.h CalibrationReader.cpp
        triclops/TriclopsFile.h triclops/TriclopsFile.cpp
        triclops/TriclopsWarp.h triclops/TriclopsWarp.cpp
        triclops/TriclopsGeometry.h triclops/TriclopsGeometry.cpp
    DEPENDS base
    PUBLIC opencv_core Eigen3::Eigen
    PRIVATE opencv_imgproc opencv_calib3d)
