# stereo-avoid: a thin main over the core and ui libraries.
add_library(stereoavoid_app STATIC
    CommandLine.h CommandLine.cpp
    ExitCode.h
    FrameOutputs.h FrameOutputs.cpp
    HeadlessRun.h HeadlessRun.cpp
    EvaluateRun.h EvaluateRun.cpp
    SourceEndWatch.h
    SweepOutput.h SweepOutput.cpp
    CalibrateRun.h CalibrateRun.cpp
)
target_link_libraries(stereoavoid_app
    PUBLIC StereoAvoid::Core
    PRIVATE StereoAvoid::Warnings)

# The parts of the program that open windows.
add_library(stereoavoid_app_gui STATIC
    GuiStart.h GuiStart.cpp
    WindowRun.h WindowRun.cpp
    ScreenshotRun.h ScreenshotRun.cpp
)
target_link_libraries(stereoavoid_app_gui
    PUBLIC stereoavoid_app StereoAvoid::Ui
    PRIVATE StereoAvoid::Warnings)

qt_add_executable(stereo-avoid main.cpp)
target_link_libraries(stereo-avoid PRIVATE stereoavoid_app stereoavoid_app_gui StereoAvoid::Ui StereoAvoid::Warnings)
install(TARGETS stereo-avoid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
