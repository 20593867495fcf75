# stereo-avoid: a thin main over the core and ui libraries.
add_library(stereoavoid_app STATIC
    CommandLine.h CommandLine.cpp
    DisparitySource.h DisparitySource.cpp
    ExitCode.h
    HeadlessRun.h HeadlessRun.cpp
)
target_link_libraries(stereoavoid_app
    PUBLIC StereoAvoid::Core
    PRIVATE StereoAvoid::Warnings)

qt_add_executable(stereo-avoid main.cpp)
target_link_libraries(stereo-avoid PRIVATE stereoavoid_app StereoAvoid::Ui StereoAvoid::Warnings)
install(TARGETS stereo-avoid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
