# One Qt Test executable per class, registered with CTest. Benchmarks are built here too but are
# programs that print figures, not tests.
set(STEREOAVOID_TEST_DATA "${PROJECT_SOURCE_DIR}/resources/samples")
get_filename_component(STEREOAVOID_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

function(stereoavoid_add_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE Qt6::Test StereoAvoid::Warnings ${ARG_LIBRARIES})
    target_compile_definitions(${name} PRIVATE
        STEREOAVOID_TEST_DATA="${STEREOAVOID_TEST_DATA}")
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

add_subdirectory(core)
add_subdirectory(app)
add_subdirectory(ui)
add_subdirectory(stereo)
add_subdirectory(capture)
add_subdirectory(pipeline)
add_subdirectory(teleop)
add_subdirectory(benchmarks)
add_subdirectory(packaging)
