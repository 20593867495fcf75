stereoavoid_add_test(tst_course SOURCES tst_course.cpp CourseObjects.h LIBRARIES StereoAvoid::Sim)
stereoavoid_add_test(tst_simrobot SOURCES tst_simrobot.cpp CourseObjects.h LIBRARIES StereoAvoid::Sim)
# The renderer's images are checked with the project's SAD matcher too.
stereoavoid_add_test(tst_courserenderer SOURCES tst_courserenderer.cpp CourseObjects.h LIBRARIES StereoAvoid::Sim StereoAvoid::Stereo)
stereoavoid_add_test(tst_simsource SOURCES tst_simsource.cpp LIBRARIES StereoAvoid::Sim)
stereoavoid_add_test(tst_groundonsim SOURCES tst_groundonsim.cpp LIBRARIES StereoAvoid::Sim StereoAvoid::Stereo)
