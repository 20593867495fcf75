# Makes the Debian package and checks what is in it: the program, its desktop entry, its icon,
# its metadata, its copyright file, and a packaged program that runs.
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
             usr/share/doc/stereo-avoid/samples/bumblebee2/BoofCV-Data_LICENSE.TXT)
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
