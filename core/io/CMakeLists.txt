# io: image pairs and folders of them, calibrating from files, frame reports and their writers,
# the bundled sample.
stereoavoid_add_module(io
    SOURCES
        ImagePairReader.h ImagePairReader.cpp
        StereoPairListing.h StereoPairListing.cpp
        CalibrationFolder.h CalibrationFolder.cpp
        FrameReport.h FrameReport.cpp
        ReportWriter.h ReportWriter.cpp
        BundledSample.h BundledSample.cpp
    DEPENDS base decision calibration
    PUBLIC Qt6::Core opencv_core
    PRIVATE opencv_imgcodecs opencv_imgproc)

qt_add_resources(stereoavoid_io "bundled_sample"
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
