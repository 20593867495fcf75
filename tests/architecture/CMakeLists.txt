# The module order of core/CMakeLists.txt, checked on every #include of core, ui and app.
add_test(NAME module_order
    COMMAND ${CMAKE_COMMAND}
        -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
        "-DMODULES=${STEREOAVOID_MODULES}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_module_order.cmake)
