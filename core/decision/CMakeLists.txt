# decision: window statistics, the three methods, their parameters, histograms, the nearest
# obstacle, the hysteresis on the suggestion. Plain C++ on the disparity map.
stereoavoid_add_module(decision
    SOURCES
        Direction.h Direction.cpp
        GroundParameters.h GroundParameters.cpp
        DecisionParameters.h DecisionParameters.cpp
        FloorModel.h FloorModel.cpp
        GroundFit.h GroundFit.cpp
        DecisionFill.h DecisionFill.cpp
        WindowStats.h WindowStats.cpp
        Decision.h Decision.cpp
        WindowHistogram.h WindowHistogram.cpp
        NearestObstacle.h NearestObstacle.cpp
        MapHealth.h MapHealth.cpp
        SuggestionStabilizer.h SuggestionStabilizer.cpp
    DEPENDS base disparity)
