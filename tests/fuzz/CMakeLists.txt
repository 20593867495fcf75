# Fuzz targets, one a parser (docs/fuzzing.md). Each folder's main.cpp holds one
# LLVMFuzzerTestOneInput. With STEREOAVOID_FUZZ (the fuzz preset, clang) each is a libFuzzer
# program, fuzz_NAME; in the normal build each is linked with ReplayMain.cpp instead, and the CTest
# test fuzz_replay_NAME runs its seed corpus (corpus/NAME) and every crash kept (regressions/NAME).
set(fuzz_dir "${CMAKE_CURRENT_SOURCE_DIR}")

function(stereoavoid_add_fuzz_target name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    set(inputs "${fuzz_dir}/corpus/${name}" "${fuzz_dir}/regressions/${name}")
    if(STEREOAVOID_FUZZ)
        # libFuzzer refuses a folder that is not there (ReplayMain takes it as empty).
        foreach(input IN LISTS inputs)
            if(NOT EXISTS "${input}")
                list(REMOVE_ITEM inputs "${input}")
            endif()
        endforeach()
        set(target fuzz_${name})
        add_executable(${target} ${name}/main.cpp ${ARG_SOURCES})
        target_link_options(${target} PRIVATE -fsanitize=fuzzer)
        # Under the sanitizers too: libFuzzer runs the given files once each and stops.
        add_test(NAME fuzz_replay_${name} COMMAND ${target} -runs=0 ${inputs})
    else()
        set(target fuzz_replay_${name})
        add_executable(${target} ${name}/main.cpp ReplayMain.cpp ${ARG_SOURCES})
        add_test(NAME fuzz_replay_${name} COMMAND ${target} ${inputs})
    endif()
    target_link_libraries(${target} PRIVATE StereoAvoid::Warnings ${ARG_LIBRARIES})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 60 LABELS fuzz
                         ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

stereoavoid_add_fuzz_target(disparity_map LIBRARIES StereoAvoid::Pipeline)
stereoavoid_add_fuzz_target(calibration_opencv LIBRARIES StereoAvoid::Stereo)
stereoavoid_add_fuzz_target(calibration_ros LIBRARIES StereoAvoid::Stereo)
stereoavoid_add_fuzz_target(calibration_boofcv LIBRARIES StereoAvoid::Stereo)
stereoavoid_add_fuzz_target(calibration_triclops LIBRARIES StereoAvoid::Stereo)
stereoavoid_add_fuzz_target(triclops_profile LIBRARIES StereoAvoid::Settings)
stereoavoid_add_fuzz_target(profile_file LIBRARIES StereoAvoid::Settings)
stereoavoid_add_fuzz_target(settings_json LIBRARIES StereoAvoid::Settings)
stereoavoid_add_fuzz_target(replay_frames LIBRARIES StereoAvoid::Capture opencv_imgcodecs)
stereoavoid_add_fuzz_target(bumblebee_frame LIBRARIES StereoAvoid::Capture)
stereoavoid_add_fuzz_target(course LIBRARIES StereoAvoid::Sim)
# The program's command line, compiled in from app/ so that the fuzz build needs no more of app/.
stereoavoid_add_fuzz_target(command_line
    SOURCES ${PROJECT_SOURCE_DIR}/app/CommandLine.cpp
    LIBRARIES StereoAvoid::Core)
