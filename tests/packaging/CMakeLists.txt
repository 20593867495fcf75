# Builds the .deb, unpacks it into a scratch folder and runs the packaged program's --version.
add_test(NAME package_deb
    COMMAND ${CMAKE_COMMAND}
        -DBUILD_DIR=${PROJECT_BINARY_DIR}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb
        -DEXPECTED_VERSION=${PROJECT_VERSION}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.cmake)
set_tests_properties(package_deb PROPERTIES TIMEOUT 300)
