stereoavoid_add_test(tst_windowoverlayview SOURCES tst_windowoverlayview.cpp LIBRARIES StereoAvoid::Ui)
stereoavoid_add_test(tst_mainwindow SOURCES tst_mainwindow.cpp LIBRARIES StereoAvoid::Ui)
stereoavoid_add_test(tst_insightwidgets SOURCES tst_insightwidgets.cpp LIBRARIES StereoAvoid::Ui)
stereoavoid_add_test(tst_parameterpanel SOURCES tst_parameterpanel.cpp LIBRARIES StereoAvoid::Ui)
