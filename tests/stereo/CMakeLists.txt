stereoavoid_add_test(tst_stereomatcher SOURCES tst_stereomatcher.cpp LIBRARIES StereoAvoid::Stereo StereoAvoid::Io)
stereoavoid_add_test(tst_rectifier SOURCES tst_rectifier.cpp LIBRARIES StereoAvoid::Stereo)
stereoavoid_add_test(tst_stereoprocessor SOURCES tst_stereoprocessor.cpp LIBRARIES StereoAvoid::Stereo StereoAvoid::Io)
stereoavoid_add_test(tst_sadblockmatcher SOURCES tst_sadblockmatcher.cpp LIBRARIES StereoAvoid::Stereo StereoAvoid::Io)
