# calibration: the stereo camera model, the chessboard calibrator and a calibration session
# (pair verdicts, coverage, the background job), one file per calibration format (the detail
# header is this module's own), and Point Grey's Triclops factory file in triclops/.
stereoavoid_add_module(calibration
    SOURCES
        StereoCalibration.h StereoCalibration.cpp
        StereoCalibrator.h StereoCalibrator.cpp
        CalibrationReader.h CalibrationReader.cpp
        CalibrationFileDetail.h CalibrationFileDetail.cpp
        OpenCvCalibrationFile.h OpenCvCalibrationFile.cpp
        RosCameraInfo.h RosCameraInfo.cpp
        BoofCvCalibration.h BoofCvCalibration.cpp
        CalibrationWriter.h CalibrationWriter.cpp
        BoardCoverage.h BoardCoverage.cpp
        CalibrationSession.h CalibrationSession.cpp
        triclops/TriclopsFile.h triclops/TriclopsFile.cpp
        triclops/TriclopsWarp.h triclops/TriclopsWarp.cpp
        triclops/TriclopsGeometry.h triclops/TriclopsGeometry.cpp
        triclops/TriclopsCalFile.h triclops/TriclopsCalFile.cpp
    DEPENDS base decision
    PUBLIC opencv_core Eigen3::Eigen
    PRIVATE opencv_imgproc opencv_calib3d)
