add_executable(bench_decision bench_decision.cpp)
target_link_libraries(bench_decision PRIVATE StereoAvoid::Core StereoAvoid::Warnings)
