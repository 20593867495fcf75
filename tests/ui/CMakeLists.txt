stereoavoid_add_test(tst_disparityview SOURCES tst_disparityview.cpp LIBRARIES StereoAvoid::Ui)
stereoavoid_add_test(tst_mainwindow SOURCES tst_mainwindow.cpp LIBRARIES StereoAvoid::Ui)
