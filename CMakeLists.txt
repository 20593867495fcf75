cmake_minimum_required(VERSION 3.25)

project(StereoAvoid
    VERSION 0.1.0
    DESCRIPTION "Obstacle avoidance for mobile robots using solely stereo vision"
    HOMEPAGE_URL "https://stereoavoid.example.org"
    LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Network Test)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)

qt_standard_project_setup()

# Warnings for our own targets only; third-party headers come in as system includes.
add_library(stereoavoid_warnings INTERFACE)
add_library(StereoAvoid::Warnings ALIAS stereoavoid_warnings)
target_compile_options(stereoavoid_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

option(STEREOAVOID_BUILD_TESTS "Build the test suite and benchmarks" ON)
# The fuzz preset: core and its libFuzzer targets only (docs/fuzzing.md), with clang's sanitizers.
option(STEREOAVOID_FUZZ "Build only core and the libFuzzer targets of tests/fuzz" OFF)

if(STEREOAVOID_FUZZ)
    add_subdirectory(core)
    # clang ignores the "#pragma GCC target" that builds the SAD kernels for AVX2 and AVX-512:
    # these two files are told the build has them already, so that they take their plain path
    # (the baseline kernel), and no code of the fuzz build needs more than the normal build's CPU.
    set_source_files_properties(core/stereo/sad/SadBlockMatcherAvx2.cpp core/stereo/sad/SadBlockMatcherAvx512.cpp
        DIRECTORY core/stereo PROPERTIES COMPILE_DEFINITIONS "__AVX2__;__AVX512BW__")
    enable_testing()
    add_subdirectory(tests/fuzz)
    return()
endif()

add_subdirectory(core)
add_subdirectory(ui)
add_subdirectory(app)
add_subdirectory(resources)
add_subdirectory(packaging)

if(STEREOAVOID_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
