stereoavoid_add_test(tst_windowstats SOURCES tst_windowstats.cpp LIBRARIES StereoAvoid::Decision)
stereoavoid_add_test(tst_decision SOURCES tst_decision.cpp LIBRARIES StereoAvoid::Decision)
stereoavoid_add_test(tst_windowhistogram SOURCES tst_windowhistogram.cpp LIBRARIES StereoAvoid::Decision)
stereoavoid_add_test(tst_maphealth SOURCES tst_maphealth.cpp LIBRARIES StereoAvoid::Decision)
