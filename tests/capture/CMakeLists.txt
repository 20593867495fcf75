stereoavoid_add_test(tst_bumblebeeimage SOURCES tst_bumblebeeimage.cpp LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_bumblebee2camera SOURCES tst_bumblebee2camera.cpp FakeDc1394Bus.h FakeDc1394Bus.cpp
    LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_bumblebee2features SOURCES tst_bumblebee2features.cpp FakeDc1394Bus.h FakeDc1394Bus.cpp
    LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_dc1394cameralist SOURCES tst_dc1394cameralist.cpp FakeDc1394Bus.h FakeDc1394Bus.cpp
    LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_filesources SOURCES tst_filesources.cpp LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_sessionrecorder SOURCES tst_sessionrecorder.cpp LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_replaysource SOURCES tst_replaysource.cpp LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_cameracontrols SOURCES tst_cameracontrols.cpp LIBRARIES StereoAvoid::Capture)
stereoavoid_add_test(tst_newestframereader SOURCES tst_newestframereader.cpp LIBRARIES StereoAvoid::Capture)
