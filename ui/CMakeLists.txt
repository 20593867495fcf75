# The operator interface: widgets on top of the core library. QImage and QPixmap live here only.
add_library(stereoavoid_ui STATIC
    DirectionStyle.h DirectionStyle.cpp
    WindowStyle.h WindowStyle.cpp
    ImageConversion.h ImageConversion.cpp
    SweepPlot.h SweepPlot.cpp
    SuggestionWidget.h SuggestionWidget.cpp
    WindowStatsPanel.h WindowStatsPanel.cpp
    SourcePanel.h SourcePanel.cpp
    CameraPanel.h CameraPanel.cpp
    FileDialogs.h FileDialogs.cpp
    UiSettings.h
    DisparityColorizer.h DisparityColorizer.cpp
    DecisionMasks.h DecisionMasks.cpp
    WindowOverlayView.h WindowOverlayView.cpp
    MainWindow.h MainWindow.cpp MainWindowMenus.cpp
    SavedWindowState.h SavedWindowState.cpp
    ViewPair.h ViewPair.cpp
    StopButton.h StopButton.cpp
    OperatorKeys.h
    FieldKeyFilter.h FieldKeyFilter.cpp
    StatusReadouts.h StatusReadouts.cpp
    AxisTicks.h
    PlotPalette.h
    ColorBar.h ColorBar.cpp
    DisparityHistogram.h DisparityHistogram.cpp
    SuggestionTimeline.h SuggestionTimeline.cpp
    FractionBar.h FractionBar.cpp
    ParameterPanel.h ParameterPanel.cpp
    CalibrationWizard.h CalibrationWizard.cpp
    CalibrationPictures.h CalibrationPictures.cpp
    TeleopPanel.h TeleopPanel.cpp
    TeleopView.h TeleopView.cpp
    CourseView.h CourseView.cpp
    CoursePanel.h CoursePanel.cpp
)
add_library(StereoAvoid::Ui ALIAS stereoavoid_ui)
target_link_libraries(stereoavoid_ui
    PUBLIC StereoAvoid::Core Qt6::Widgets
    PRIVATE StereoAvoid::Warnings)
