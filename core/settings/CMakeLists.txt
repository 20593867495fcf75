# settings: every operator setting, the parameter table that drives the command line, the panel
# and profiles; JSON, profile files, sweeps.
stereoavoid_add_module(settings
    SOURCES
        Settings.h
        CameraSettings.h CameraSettings.cpp
        ParameterTable.h ParameterTable.cpp
        SettingsJson.h SettingsJson.cpp
        ProfileFile.h ProfileFile.cpp
        ParameterSweep.h ParameterSweep.cpp
        TriclopsProfile.h TriclopsProfile.cpp
        SettingsCheck.h SettingsCheck.cpp
    DEPENDS base disparity decision calibration stereo
    PUBLIC Qt6::Core)
