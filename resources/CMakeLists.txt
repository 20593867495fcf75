# Data shipped with the program: the bundled sample, the desktop entry and the icon.
install(FILES stereo-avoid.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES icons/stereo-avoid.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES org.stereoavoid.StereoAvoid.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES samples/middlebury-teddy/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/samples/middlebury-teddy)
