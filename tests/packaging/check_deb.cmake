# Makes the Debian package and checks what is in it: the program, its desktop entry, its icon,
# its metadata, its copyright file, its man page and bash completion, and a packaged program that
# runs.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

execute_process(COMMAND cpack -G DEB -B "${WORK_DIR}/out" --config "${BUILD_DIR}/CPackConfig.cmake"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cpack failed (${rc}):\n${out}\n${err}")
endif()
file(GLOB debs "${WORK_DIR}/out/*.deb")
list(LENGTH debs count)
if(NOT count EQUAL 1)
    message(FATAL_ERROR "expected one .deb in ${WORK_DIR}/out, found ${count}: ${debs}")
endif()

execute_process(COMMAND dpkg-deb --field ${debs} Package Version Depends
    OUTPUT_VARIABLE fields RESULT_VARIABLE rc)
message(STATUS "package fields:\n${fields}")
if(NOT fields MATCHES "Package: stereo-avoid" OR NOT fields MATCHES "Version: ${EXPECTED_VERSION}"
   OR NOT fields MATCHES "libqt6widgets6" OR NOT fields MATCHES "libopencv")
    message(FATAL_ERROR "unexpected package fields:\n${fields}")
endif()

execute_process(COMMAND dpkg-deb -x ${debs} "${WORK_DIR}/root" RESULT_VARIABLE rc)
foreach(path usr/bin/stereo-avoid
             usr/share/applications/stereo-avoid.desktop
             usr/share/icons/hicolor/scalable/apps/stereo-avoid.svg
             usr/share/metainfo/org.stereoavoid.StereoAvoid.metainfo.xml
             usr/share/doc/stereo-avoid/copyright
             usr/share/doc/stereo-avoid/samples/bumblebee2/BoofCV-Data_LICENSE.TXT
             usr/share/man/man1/stereo-avoid.1.gz
             usr/share/bash-completion/completions/stereo-avoid)
    if(NOT EXISTS "${WORK_DIR}/root/${path}")
        message(FATAL_ERROR "the package lacks ${path}")
    endif()
endforeach()

# The copyright file is machine-readable (DEP-5) and names the bundled sample's author and licence.
file(READ "${WORK_DIR}/root/usr/share/doc/stereo-avoid/copyright" copyright)
foreach(needed "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/"
               "Files: resources/samples/bumblebee2/*.jpg" "Peter Abeles" "License: CC-BY-4.0" "License: Expat"
               "Scharstein")
    string(FIND "${copyright}" "${needed}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "usr/share/doc/stereo-avoid/copyright lacks '${needed}'")
    endif()
endforeach()

execute_process(COMMAND "${WORK_DIR}/root/usr/bin/stereo-avoid" --version
    OUTPUT_VARIABLE version RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT version MATCHES "stereo-avoid ${EXPECTED_VERSION}")
    message(FATAL_ERROR "packaged stereo-avoid --version gave ${rc}: ${version}")
endif()
message(STATUS "packaged program: ${version}")

# The man page: gzipped (Debian's rule), found by `man stereo-avoid` where the package puts it, and
# rendered without warnings with the sections help2man and packaging/stereo-avoid.h2m give it.
set(man_page "${WORK_DIR}/root/usr/share/man/man1/stereo-avoid.1.gz")
file(READ "${man_page}" magic LIMIT 2 HEX)
if(NOT magic STREQUAL "1f8b")
    message(FATAL_ERROR "usr/share/man/man1/stereo-avoid.1.gz is not gzipped")
endif()
find_program(MAN_PROGRAM man)
if(NOT MAN_PROGRAM)
    message(FATAL_ERROR "man (Debian package man-db, in packaging/install-deps.sh) is needed to check the man page")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env MANWIDTH=100 LC_ALL=C.UTF-8
        ${MAN_PROGRAM} --warnings -M "${WORK_DIR}/root/usr/share/man" -P cat stereo-avoid
    OUTPUT_VARIABLE page ERROR_VARIABLE warnings RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT warnings STREQUAL "")
    message(FATAL_ERROR "man stereo-avoid gave ${rc}:\n${warnings}")
endif()
string(REGEX REPLACE "[ \n]+" " " page_text "${page}") # for phrases that may wrap
foreach(heading NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" EXAMPLES)
    string(FIND "${page}" "\n${heading}\n" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "man stereo-avoid lacks the section ${heading}:\n${page}")
    endif()
endforeach()
foreach(needed "NAME stereo-avoid - " "\n       --matcher <NAME>\n" "Allowed: sad, bm or sgbm"
               "stereo-avoid --headless --frames 5" "stereo-avoid ${EXPECTED_VERSION}")
    if(needed MATCHES "\n")
        string(FIND "${page}" "${needed}" at)
    else()
        string(FIND "${page_text}" "${needed}" at)
    endif()
    if(at EQUAL -1)
        message(FATAL_ERROR "man stereo-avoid lacks '${needed}':\n${page}")
    endif()
endforeach()
# help2man names the program as --version does, not by the path it ran it from.
string(FIND "${page}" "${BUILD_DIR}" at)
if(NOT at EQUAL -1)
    message(FATAL_ERROR "man stereo-avoid names the build folder ${BUILD_DIR}")
endif()
message(STATUS "man page: rendered with its sections")

# The bash completion, sourced in bash, completes the packaged program's options.
find_program(BASH_PROGRAM bash REQUIRED)
execute_process(COMMAND ${BASH_PROGRAM} "${CMAKE_CURRENT_LIST_DIR}/check_completion.sh"
        "${WORK_DIR}/root/usr/share/bash-completion/completions/stereo-avoid" "${WORK_DIR}/root/usr/bin/stereo-avoid"
    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the packaged bash completion fails its checks:\n${out}${err}")
endif()
string(STRIP "${out}" out)
message(STATUS "${out}")
