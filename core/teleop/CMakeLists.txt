# teleop: the suggestion sent to the robot (hysteresis, watchdog, the UDP stream). The only module
# that links QtNetwork.
stereoavoid_add_module(teleop
    SOURCES
        TeleopClock.h TeleopClock.cpp
        SuggestionStream.h SuggestionStream.cpp
        SuggestionLink.h SuggestionLink.cpp
    DEPENDS decision io pipeline
    PUBLIC Qt6::Core Qt6::Network)
