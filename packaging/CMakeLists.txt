# The Debian package: `cmake --workflow --preset package`, or `cpack` in a build folder.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "stereo-avoid")
set(CPACK_PACKAGE_VENDOR "StereoAvoid")
set(CPACK_PACKAGE_CONTACT "StereoAvoid developers <dev@stereoavoid.example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON) # run dependencies from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-qpa-plugins")
# Debian's machine-readable copyright file: every third-party file, its author and licence.
install(FILES copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/stereo-avoid)

# The man page and the bash completion are written from the built program's --help, so that they
# describe the options it has. help2man is in packaging/install-deps.sh; a package without the man
# page fails its test (tests/packaging).
find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
if(HELP2MAN_EXECUTABLE AND GZIP_EXECUTABLE)
    add_custom_command(OUTPUT stereo-avoid.1 stereo-avoid.1.gz
        COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen ${HELP2MAN_EXECUTABLE} --no-info --section=1
            --include=${CMAKE_CURRENT_SOURCE_DIR}/stereo-avoid.h2m
            --output=${CMAKE_CURRENT_BINARY_DIR}/stereo-avoid.1 $<TARGET_FILE:stereo-avoid>
        # -n: no name or time stamp in the archive, so that the same page gives the same file
        COMMAND ${GZIP_EXECUTABLE} -n -9 -f -k ${CMAKE_CURRENT_BINARY_DIR}/stereo-avoid.1
        DEPENDS stereo-avoid ${CMAKE_CURRENT_SOURCE_DIR}/stereo-avoid.h2m
        COMMENT "Writing the man page stereo-avoid.1 from stereo-avoid --help"
        VERBATIM)
    add_custom_target(man_page ALL DEPENDS stereo-avoid.1.gz)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stereo-avoid.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
    message(WARNING "help2man or gzip not found: no man page is built, and the package will lack it "
                    "(packaging/install-deps.sh installs help2man)")
endif()

file(GLOB bundled_courses CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/courses/*.json)
add_custom_command(OUTPUT stereo-avoid.bash
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:stereo-avoid>
        -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/stereo-avoid.bash.in
        -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/stereo-avoid.bash
        -DCOURSES_DIR=${PROJECT_SOURCE_DIR}/resources/courses
        -P ${CMAKE_CURRENT_SOURCE_DIR}/bash-completion.cmake
    DEPENDS stereo-avoid ${CMAKE_CURRENT_SOURCE_DIR}/stereo-avoid.bash.in
        ${CMAKE_CURRENT_SOURCE_DIR}/bash-completion.cmake ${bundled_courses}
    COMMENT "Writing the bash completion of stereo-avoid from its --help"
    VERBATIM)
add_custom_target(bash_completion ALL DEPENDS stereo-avoid.bash)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stereo-avoid.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME stereo-avoid)

set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}/package")
include(CPack)
