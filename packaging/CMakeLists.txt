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
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}/package")
include(CPack)
