add_executable(bench_decision bench_decision.cpp)
target_link_libraries(bench_decision PRIVATE StereoAvoid::Core StereoAvoid::Warnings)

add_executable(bench_stereo bench_stereo.cpp)
target_link_libraries(bench_stereo PRIVATE StereoAvoid::Core StereoAvoid::Warnings)
target_compile_definitions(bench_stereo PRIVATE STEREOAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE StereoAvoid::Core StereoAvoid::Warnings)
target_compile_definitions(bench_pipeline PRIVATE STEREOAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_sad bench_sad.cpp)
target_link_libraries(bench_sad PRIVATE StereoAvoid::Core StereoAvoid::Warnings)
target_compile_definitions(bench_sad PRIVATE STEREOAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE StereoAvoid::Sim StereoAvoid::Stereo StereoAvoid::Warnings)

# The floor of SPEC 4b: labelling and fitting it beside the SAD matcher, on simulated courses and
# on real frames read from the shared data folder.
add_executable(bench_ground bench_ground.cpp)
target_link_libraries(bench_ground PRIVATE StereoAvoid::Sim StereoAvoid::Stereo StereoAvoid::Warnings opencv_imgcodecs)
target_compile_definitions(bench_ground PRIVATE
    STEREOAVOID_TESTS_DATA="${STEREOAVOID_TESTS_DATA}"
    STEREOAVOID_SHARED_DATA="${STEREOAVOID_SHARED_DATA}")

# Decisions on matched maps against ground truth, for each matcher and each fill of SPEC 4d.
add_executable(bench_fidelity bench_fidelity.cpp)
target_link_libraries(bench_fidelity PRIVATE StereoAvoid::Sim StereoAvoid::Stereo StereoAvoid::Io StereoAvoid::Warnings)
target_compile_definitions(bench_fidelity PRIVATE STEREOAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
