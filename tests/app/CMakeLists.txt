# The program as a user runs it: ProgramRun starts the built stereo-avoid.
add_library(stereoavoid_program_run STATIC ProgramRun.h ProgramRun.cpp)
target_link_libraries(stereoavoid_program_run PUBLIC Qt6::Core PRIVATE StereoAvoid::Warnings)
target_include_directories(stereoavoid_program_run PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(stereoavoid_program_run PRIVATE STEREOAVOID_EXECUTABLE="$<TARGET_FILE:stereo-avoid>")

stereoavoid_add_test(tst_cli SOURCES tst_cli.cpp LIBRARIES stereoavoid_program_run StereoAvoid::Ui Qt6::Network)
target_compile_definitions(tst_cli PRIVATE STEREOAVOID_EXECUTABLE="$<TARGET_FILE:stereo-avoid>")
add_dependencies(tst_cli stereo-avoid)
stereoavoid_add_test(tst_simcli SOURCES tst_simcli.cpp LIBRARIES stereoavoid_program_run Qt6::Gui)
add_dependencies(tst_simcli stereo-avoid)
stereoavoid_add_test(tst_windowrun SOURCES tst_windowrun.cpp LIBRARIES stereoavoid_app_gui)
