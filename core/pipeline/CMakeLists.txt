# pipeline: the capture and processing threads, the newest-frame mailboxes, the frame analyzer.
stereoavoid_add_module(pipeline
    SOURCES
        LatestSlot.h
        FrameAnalyzer.h FrameAnalyzer.cpp
        Pipeline.h Pipeline.cpp
        SourceOpening.h SourceOpening.cpp
    DEPENDS base decision stereo settings io capture
    PUBLIC Qt6::Core
    PRIVATE opencv_imgproc)
