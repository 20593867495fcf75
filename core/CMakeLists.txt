# The core library: capture, stereo and decisions. QtCore, OpenCV and Eigen only: it never
# links QtGui or QtWidgets, so GUI headers cannot creep in.
configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/Version.h @ONLY)

add_library(stereoavoid_core STATIC
    DecisionParameters.h
    Direction.h
    EnumNames.cpp
    DisparityMap.h DisparityMap.cpp
    DisparityReader.h DisparityReader.cpp
    DisparityWriter.h DisparityWriter.cpp
    DisparityScore.h DisparityScore.cpp
    WindowStats.h WindowStats.cpp
    Decision.h Decision.cpp
    Settings.h
    MatcherParameters.h MatcherParameters.cpp
    StereoPairCheck.h StereoPairCheck.cpp
    StereoMatcher.h StereoMatcher.cpp
    Rectifier.h Rectifier.cpp
    StereoProcessor.h StereoProcessor.cpp
    FrameAnalyzer.h FrameAnalyzer.cpp
    ImagePairReader.h ImagePairReader.cpp
    SettingsJson.h SettingsJson.cpp
    ProfileFile.h ProfileFile.cpp
    WindowHistogram.h WindowHistogram.cpp
    NearestObstacle.h NearestObstacle.cpp
    ParameterTable.h ParameterTable.cpp
    FrameReport.h FrameReport.cpp
    ReportWriter.h ReportWriter.cpp
    ParameterSweep.h ParameterSweep.cpp
    Logging.h Logging.cpp
    BundledSample.h BundledSample.cpp
    StereoCalibration.h StereoCalibration.cpp
    CalibrationReader.h CalibrationReader.cpp
    capture/FrameSource.h capture/FrameSource.cpp
    capture/PacedClock.h capture/PacedClock.cpp
    capture/StereoPairListing.h capture/StereoPairListing.cpp
    capture/ImageSequenceSource.h capture/ImageSequenceSource.cpp
    capture/SideBySideVideoSource.h capture/SideBySideVideoSource.cpp
    capture/SessionRecorder.h capture/SessionRecorder.cpp
    capture/ReplaySource.h capture/ReplaySource.cpp
    capture/SourceFactory.h capture/SourceFactory.cpp
    teleop/SuggestionStabilizer.h teleop/SuggestionStabilizer.cpp
    teleop/SuggestionStream.h teleop/SuggestionStream.cpp
    teleop/SuggestionLink.h teleop/SuggestionLink.cpp
    pipeline/LatestSlot.h
    pipeline/Pipeline.h pipeline/Pipeline.cpp
    capture/Dc1394Bus.h
    capture/LibDc1394Bus.h capture/LibDc1394Bus.cpp
    capture/BumblebeeImage.h capture/BumblebeeImage.cpp
    capture/Bumblebee2Camera.h capture/Bumblebee2Camera.cpp
    StereoCalibrator.h StereoCalibrator.cpp
    TriclopsCalibration.h TriclopsCalibration.cpp
    SadBlockMatcher.h SadBlockMatcher.cpp
    SadBlockBand.h SadBlockKernel.h SadBlockMatcherAvx2.cpp
)
add_library(StereoAvoid::Core ALIAS stereoavoid_core)

target_include_directories(stereoavoid_core PUBLIC
    ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(stereoavoid_core
    PUBLIC Qt6::Core Qt6::Network opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_videoio Eigen3::Eigen
    PRIVATE StereoAvoid::Warnings PkgConfig::DC1394)
# OpenMP SIMD pragmas only: vectorised reductions without a threading runtime.
target_compile_options(stereoavoid_core PRIVATE -fopenmp-simd)

qt_add_resources(stereoavoid_core "bundled_sample"
    PREFIX "/samples"
    BASE "${PROJECT_SOURCE_DIR}/resources/samples"
    FILES
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/stereo.yaml"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/chair01_left.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/chair01_right.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/garden01_left.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/garden01_right.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/lantern01_left.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/lantern01_right.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/stones01_left.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/stones01_right.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/wall01_left.jpg"
        "${PROJECT_SOURCE_DIR}/resources/samples/bumblebee2/wall01_right.jpg")
