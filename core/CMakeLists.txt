# The core library: capture, stereo and decisions, as modules. QtCore, OpenCV and Eigen only:
# no module links QtGui or QtWidgets, so GUI headers cannot creep in.
#
# The modules in their one order: a module may include and link only the modules before it.
#
#   base < disparity < decision < calibration < stereo < settings < io < capture < sim < pipeline < teleop
#
# The simulator's place is between capture and pipeline (a source like the others, fed by the
# pipeline's suggestions). Ground handling belongs in decision. Only teleop links QtNetwork and
# only capture links libdc1394. tests/architecture checks every #include against this order.
set(STEREOAVOID_MODULES base disparity decision calibration stereo settings io capture sim pipeline teleop
    CACHE INTERNAL "core's modules, lowest first")

# stereoavoid_add_module(NAME SOURCES ... [DEPENDS lower modules] [PUBLIC libs] [PRIVATE libs])
# DEPENDS names the modules that NAME's files include directly (docs/architecture.md draws them).
# makes stereoavoid_NAME (alias StereoAvoid::Name) and refuses a dependency on a module that is
# not below NAME.
function(stereoavoid_add_module name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PUBLIC;PRIVATE" ${ARGN})
    list(FIND STEREOAVOID_MODULES ${name} own)
    if(own EQUAL -1)
        message(FATAL_ERROR "core module '${name}' is not in STEREOAVOID_MODULES")
    endif()
    set(links "")
    foreach(dep IN LISTS ARG_DEPENDS)
        list(FIND STEREOAVOID_MODULES ${dep} index)
        if(index EQUAL -1 OR NOT index LESS own)
            message(FATAL_ERROR "core module '${name}' may not depend on '${dep}': "
                "only on modules before it in ${STEREOAVOID_MODULES}")
        endif()
        list(APPEND links stereoavoid_${dep})
    endforeach()
    add_library(stereoavoid_${name} STATIC ${ARG_SOURCES})
    string(SUBSTRING ${name} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${name} 1 -1 rest)
    add_library(StereoAvoid::${first}${rest} ALIAS stereoavoid_${name})
    target_include_directories(stereoavoid_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(stereoavoid_${name}
        PUBLIC ${links} ${ARG_PUBLIC}
        PRIVATE StereoAvoid::Warnings ${ARG_PRIVATE})
    # OpenMP SIMD pragmas only: vectorised reductions without a threading runtime.
    target_compile_options(stereoavoid_${name} PRIVATE -fopenmp-simd)
endfunction()

foreach(module IN LISTS STEREOAVOID_MODULES)
    add_subdirectory(${module})
endforeach()

# Everything of core, for the window and the program.
add_library(stereoavoid_core INTERFACE)
add_library(StereoAvoid::Core ALIAS stereoavoid_core)
list(TRANSFORM STEREOAVOID_MODULES PREPEND stereoavoid_ OUTPUT_VARIABLE all_modules)
target_link_libraries(stereoavoid_core INTERFACE ${all_modules})
