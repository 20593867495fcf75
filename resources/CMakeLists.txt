# Data shipped with the program: the desktop entry, the icon, the metadata, the bundled sample's
# attribution.
install(FILES stereo-avoid.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES icons/stereo-avoid.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES org.stereoavoid.StereoAvoid.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
# The bundled sample is compiled into the program (core/io); its authors' licence travels with it.
install(FILES samples/bumblebee2/README.md samples/bumblebee2/BoofCV-Data_LICENSE.TXT
              samples/bumblebee2/BoofCV-Data_README.TXT
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/stereo-avoid/samples/bumblebee2)
