# The operator interface: widgets on top of the core library. QImage and QPixmap live here only.
add_library(stereoavoid_ui STATIC
    DirectionStyle.h DirectionStyle.cpp
    DisparityColorizer.h DisparityColorizer.cpp
    DisparityView.h DisparityView.cpp
    MainWindow.h MainWindow.cpp
)
add_library(StereoAvoid::Ui ALIAS stereoavoid_ui)
target_link_libraries(stereoavoid_ui
    PUBLIC StereoAvoid::Core Qt6::Widgets
    PRIVATE StereoAvoid::Warnings)
