# pipeline: the capture and processing threads, the newest-frame mailboxes, the frame analyzer,
# and opening every kind of source by its spec (capture's and the simulator's).
stereoavoid_add_module(pipeline
    SOURCES
        LatestSlot.h
        FrameAnalyzer.h FrameAnalyzer.cpp
        Pipeline.h Pipeline.cpp
        SourceOpening.h SourceOpening.cpp
        FrameSources.h FrameSources.cpp
        CourseEvaluation.h CourseEvaluation.cpp
    DEPENDS base decision stereo settings io capture sim
    PUBLIC Qt6::Core
    PRIVATE opencv_imgproc)
