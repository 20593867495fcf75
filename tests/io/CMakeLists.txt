stereoavoid_add_test(tst_framereport SOURCES tst_framereport.cpp LIBRARIES StereoAvoid::Io)
stereoavoid_add_test(tst_stereopairlisting SOURCES tst_stereopairlisting.cpp LIBRARIES StereoAvoid::Io)
