# stereo: rectification and the matchers (OpenCV's BM and SGBM, our SAD matcher in sad/).
stereoavoid_add_module(stereo
    SOURCES
        MatcherParameters.h MatcherParameters.cpp
        StereoPairCheck.h StereoPairCheck.cpp
        StereoMatcher.h StereoMatcher.cpp
        Rectifier.h Rectifier.cpp
        SpeckleFilter.h SpeckleFilter.cpp
        StereoProcessor.h StereoProcessor.cpp
        sad/SadBlockMatcher.h sad/SadBlockMatcher.cpp
        sad/SadBlockBand.h sad/SadBlockKernel.h sad/SadBlockMatcherAvx2.cpp sad/SadBlockMatcherAvx512.cpp
    DEPENDS base disparity calibration
    PUBLIC opencv_core
    PRIVATE opencv_imgproc opencv_calib3d)
