# One Qt Test executable per class, registered with CTest, in one folder per module. Benchmarks
# are built here too but are programs that print figures, not tests.
set(STEREOAVOID_TEST_DATA "${PROJECT_SOURCE_DIR}/resources/samples")
set(STEREOAVOID_TESTS_DATA "${PROJECT_SOURCE_DIR}/tests/data")
# Third-party data beside the project; tests that read it skip with a message when it is absent.
get_filename_component(STEREOAVOID_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# A test links the module it tests (and what that module links), so that a test compiles only
# against what its module may see.
function(stereoavoid_add_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE Qt6::Test StereoAvoid::Warnings ${ARG_LIBRARIES})
    target_compile_definitions(${name} PRIVATE
        STEREOAVOID_TEST_DATA="${STEREOAVOID_TEST_DATA}"
        STEREOAVOID_TESTS_DATA="${STEREOAVOID_TESTS_DATA}"
        STEREOAVOID_SHARED_DATA="${STEREOAVOID_SHARED_DATA}")
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

add_subdirectory(architecture)
add_subdirectory(disparity)
add_subdirectory(decision)
add_subdirectory(calibration)
add_subdirectory(stereo)
add_subdirectory(settings)
add_subdirectory(io)
add_subdirectory(capture)
add_subdirectory(sim)
add_subdirectory(pipeline)
add_subdirectory(teleop)
add_subdirectory(ui)
add_subdirectory(app)
add_subdirectory(benchmarks)
add_subdirectory(packaging)
add_subdirectory(docs)
add_subdirectory(fuzz)
