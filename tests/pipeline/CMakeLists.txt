stereoavoid_add_test(tst_pipeline SOURCES tst_pipeline.cpp LIBRARIES StereoAvoid::Pipeline)
set_tests_properties(tst_pipeline PROPERTIES LABELS "pipeline")
stereoavoid_add_test(tst_sourceopening SOURCES tst_sourceopening.cpp LIBRARIES StereoAvoid::Pipeline)
stereoavoid_add_test(tst_courseevaluation SOURCES tst_courseevaluation.cpp LIBRARIES StereoAvoid::Pipeline)
