# The docs' pictures are made by docs/figures/make.sh from the program's output: making one of
# them on every test run keeps the script working.
add_test(NAME docs_figures
    COMMAND ${CMAKE_COMMAND}
        -DSCRIPT=${PROJECT_SOURCE_DIR}/docs/figures/make.sh
        -DPROGRAM=$<TARGET_FILE:stereo-avoid>
        -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_figures.cmake)
set_tests_properties(docs_figures PROPERTIES TIMEOUT 120)
