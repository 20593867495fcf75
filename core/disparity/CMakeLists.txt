# disparity: the disparity map, how files store it, its readers and writer, scores against truth.
stereoavoid_add_module(disparity
    SOURCES
        DisparityMap.h DisparityMap.cpp
        DisparityEncoding.h
        DisparityReader.h DisparityReader.cpp
        DisparityWriter.h DisparityWriter.cpp
        DisparityScore.h DisparityScore.cpp
    DEPENDS base
    PUBLIC opencv_core
    PRIVATE opencv_imgcodecs)
