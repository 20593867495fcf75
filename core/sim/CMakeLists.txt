# sim: simulated courses (SPEC 4c): the course file, a ray-cast stereo renderer with exact ground
# truth, the robot's motion and collision rules one decision tick at a time, the courses bundled
# with the program, and the closed-loop frame source (sim:COURSE).
stereoavoid_add_module(sim
    SOURCES
        Course.h Course.cpp
        CourseRenderer.h CourseRenderer.cpp
        SimRobot.h SimRobot.cpp
        BundledCourses.h BundledCourses.cpp
        SimSource.h SimSource.cpp
    DEPENDS base decision calibration capture
    PUBLIC Qt6::Core opencv_core Eigen3::Eigen)

qt_add_resources(stereoavoid_sim "bundled_courses"
    PREFIX "/courses"
    BASE "${PROJECT_SOURCE_DIR}/resources/courses"
    FILES
        "${PROJECT_SOURCE_DIR}/resources/courses/corridor.json"
        "${PROJECT_SOURCE_DIR}/resources/courses/room.json"
        "${PROJECT_SOURCE_DIR}/resources/courses/dead-end.json"
        "${PROJECT_SOURCE_DIR}/resources/courses/pillar.json"
        "${PROJECT_SOURCE_DIR}/resources/courses/garden.json"
        "${PROJECT_SOURCE_DIR}/resources/courses/pitched.json")
