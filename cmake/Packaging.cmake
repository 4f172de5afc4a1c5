# Installation (cmake --install) and the Debian package (cpack -G DEB).
# The layout is what InstallLayout.h looks for: binaries in bin/, the presets
# in share/skingraph/presets relative to them.
include(GNUInstallDirs)
set(CMAKE_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/skingraph)  # Debian's name, not the project's

install(TARGETS skingraph skingraph-cook skingraph-mesh-import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Loaded at the first image read or write (nodes/io/ImageCodec.h), found relative to the binary.
install(TARGETS skingraph_image_codec LIBRARY DESTINATION lib/skingraph)
install(DIRECTORY ${SKINGRAPH_PRESET_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/skingraph/presets)
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/app/desktop/skingraph.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${CMAKE_SOURCE_DIR}/app/desktop/skingraph.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)

set(CPACK_PACKAGE_NAME skingraph)
set(CPACK_PACKAGE_VENDOR "SkinGraph")
set(CPACK_PACKAGE_CONTACT "SkinGraph developers <skingraph@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Node-graph look-dev tool for photo-real human skin normal maps")
set(CPACK_PACKAGE_DESCRIPTION "SkinGraph grows fine-scale human skin normal maps (Haro, Guenter and Essa 2001) \
in a node graph: photometric stereo, multiresolution texture synthesis, region splines and a Lafortune \
BRDF preview. It ships the Qt editor (skingraph), the headless cook (skingraph-cook) and the preset graphs.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Dependencies from the binaries' own shared libraries (dpkg-shlibdeps), plus
# what is loaded at run time rather than linked: Mesa's OSMesa and EGL for the
# headless renders, and Qt's xcb platform plugin for the editor.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6, libegl1, libegl-mesa0, qt6-qpa-plugins")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
include(CPack)
