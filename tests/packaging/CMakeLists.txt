# Builds the .deb, unpacks it into a scratch folder, reads its man page, tries its bash completion
# and runs the packaged program's --version.
add_test(NAME package_deb
    COMMAND ${CMAKE_COMMAND}
        -DBUILD_DIR=${PROJECT_BINARY_DIR}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb
        -DEXPECTED_VERSION=${PROJECT_VERSION}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.cmake)
set_tests_properties(package_deb PROPERTIES TIMEOUT 300)

# The bash completion of the build folder (packaging/), without making a package.
add_test(NAME bash_completion
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_completion.sh
        ${PROJECT_BINARY_DIR}/packaging/stereo-avoid.bash $<TARGET_FILE:stereo-avoid>)
