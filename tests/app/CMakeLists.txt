stereoavoid_add_test(tst_cli SOURCES tst_cli.cpp LIBRARIES StereoAvoid::Core Qt6::Gui Qt6::Network)
target_compile_definitions(tst_cli PRIVATE STEREOAVOID_EXECUTABLE="$<TARGET_FILE:stereo-avoid>")
add_dependencies(tst_cli stereo-avoid)
