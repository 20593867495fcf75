# base: small helpers that every module may use (enum names, size text, whole-file writes,
# stage timings, grey images, the version).
configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/base/Version.h @ONLY)
stereoavoid_add_module(base
    SOURCES
        EnumNames.h
        FileWrite.h FileWrite.cpp
        GreyImage.h GreyImage.cpp
        Stopwatch.h
        QtText.h
        SizeText.h
        Version.h.in
    PUBLIC Qt6::Core opencv_core opencv_imgproc)
target_include_directories(stereoavoid_base PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
