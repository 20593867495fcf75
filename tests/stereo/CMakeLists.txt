stereoavoid_add_test(tst_stereomatcher SOURCES tst_stereomatcher.cpp LIBRARIES StereoAvoid::Core)
target_compile_definitions(tst_stereomatcher PRIVATE STEREOAVOID_TESTS_DATA="${PROJECT_SOURCE_DIR}/tests/data")
stereoavoid_add_test(tst_rectifier SOURCES tst_rectifier.cpp LIBRARIES StereoAvoid::Core)
target_compile_definitions(tst_rectifier PRIVATE STEREOAVOID_TESTS_DATA="${PROJECT_SOURCE_DIR}/tests/data")
