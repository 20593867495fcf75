# The core library: capture, stereo and decisions. QtCore, OpenCV and Eigen only: it never
# links QtGui or QtWidgets, so GUI headers cannot creep in.
configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/Version.h @ONLY)

add_library(stereoavoid_core STATIC
    DecisionParameters.h
    Direction.h
    EnumNames.cpp
    DisparityMap.h DisparityMap.cpp
    DisparityReader.h DisparityReader.cpp
    WindowStats.h WindowStats.cpp
    Decision.h Decision.cpp
    Settings.h
    ParameterTable.h ParameterTable.cpp
    FrameReport.h FrameReport.cpp
    Logging.h Logging.cpp
    BundledSample.h BundledSample.cpp
    StereoCalibration.h StereoCalibration.cpp
    CalibrationReader.h CalibrationReader.cpp
)
add_library(StereoAvoid::Core ALIAS stereoavoid_core)

target_include_directories(stereoavoid_core PUBLIC
    ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(stereoavoid_core
    PUBLIC Qt6::Core opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d Eigen3::Eigen
    PRIVATE StereoAvoid::Warnings)
# OpenMP SIMD pragmas only: vectorised reductions without a threading runtime.
target_compile_options(stereoavoid_core PRIVATE -fopenmp-simd)

qt_add_resources(stereoavoid_core "bundled_sample"
    PREFIX "/samples"
    BASE "${PROJECT_SOURCE_DIR}/resources/samples"
    FILES "${PROJECT_SOURCE_DIR}/resources/samples/middlebury-teddy/disp2.png")
