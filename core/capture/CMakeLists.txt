# capture: frame sources (folders, videos, V4L2, replays, the bundled sample), recording, and the
# Bumblebee2 over libdc1394 in dc1394/. The only module that links libdc1394.
stereoavoid_add_module(capture
    SOURCES
        CameraControls.h CameraControls.cpp
        RobotDrive.h
        CameraList.h CameraList.cpp
        FrameSource.h FrameSource.cpp
        PacedClock.h PacedClock.cpp
        PairListSource.h PairListSource.cpp
        ImageSequenceSource.h ImageSequenceSource.cpp
        NewestFrameReader.h NewestFrameReader.cpp
        SideBySideVideoSource.h SideBySideVideoSource.cpp
        SessionRecorder.h SessionRecorder.cpp
        ReplaySource.h ReplaySource.cpp
        SwappedSource.h SwappedSource.cpp
        SourceFactory.h SourceFactory.cpp
        dc1394/Dc1394Bus.h
        dc1394/LibDc1394Bus.h dc1394/LibDc1394Bus.cpp
        dc1394/BumblebeeImage.h dc1394/BumblebeeImage.cpp
        dc1394/Dc1394Log.h
        dc1394/Bumblebee2Registers.h dc1394/Bumblebee2Registers.cpp
        dc1394/Bumblebee2FactoryCalibration.h dc1394/Bumblebee2FactoryCalibration.cpp
        dc1394/Bumblebee2Camera.h dc1394/Bumblebee2Camera.cpp
        dc1394/Bumblebee2Features.h dc1394/Bumblebee2Features.cpp
        dc1394/Dc1394CameraList.h dc1394/Dc1394CameraList.cpp
    DEPENDS base decision calibration settings io
    PUBLIC Qt6::Core opencv_core
    PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio PkgConfig::DC1394)
