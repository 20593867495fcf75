# Runs docs/figures/make.sh for the window figure into OUT_DIR and checks that it made a PNG of
# the window at the script's size, and that it refuses a figure it does not know.
file(REMOVE_RECURSE "${OUT_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env STEREO_AVOID=${PROGRAM} FIGURES_DIR=${OUT_DIR} sh ${SCRIPT} window
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make.sh window gave ${rc}:\n${out}${err}")
endif()
set(picture "${OUT_DIR}/window.png")
if(NOT EXISTS "${picture}")
    message(FATAL_ERROR "make.sh window made no ${picture}:\n${out}${err}")
endif()
# The PNG signature, then the IHDR chunk's width and height (big-endian) at bytes 16 to 23.
file(READ "${picture}" header LIMIT 24 HEX)
string(SUBSTRING "${header}" 0 16 signature)
string(SUBSTRING "${header}" 32 8 width_hex)
string(SUBSTRING "${header}" 40 8 height_hex)
math(EXPR width "0x${width_hex}")
math(EXPR height "0x${height_hex}")
if(NOT signature STREQUAL "89504e470d0a1a0a" OR NOT width EQUAL 1120 OR NOT height EQUAL 700)
    message(FATAL_ERROR "${picture} is not a 1120x700 PNG (${signature}, ${width}x${height})")
endif()
message(STATUS "make.sh window: ${width}x${height} PNG")

execute_process(COMMAND ${CMAKE_COMMAND} -E env STEREO_AVOID=${PROGRAM} FIGURES_DIR=${OUT_DIR} sh ${SCRIPT} no-such-figure
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no figure 'no-such-figure'")
    message(FATAL_ERROR "make.sh no-such-figure gave ${rc}: ${err}")
endif()
