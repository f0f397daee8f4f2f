# SPDX-License-Identifier: BSD-3-Clause
# What a bench PC gets: the binary (with its German and Spanish translations built in),
# its desktop entry, icon and AppStream metadata, the man page and the bash completion, the
# default bench profile, the sample data and the guide; a Debian package from CPack, with its
# dependencies computed by dpkg-shlibdeps (`cpack -G DEB` in the build folder).
include(GNUInstallDirs)

install(FILES coilpilot.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/coilpilot.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
configure_file(io.coilpilot.CoilPilot.metainfo.xml ${CMAKE_CURRENT_BINARY_DIR}/io.coilpilot.CoilPilot.metainfo.xml @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/io.coilpilot.CoilPilot.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${PROJECT_SOURCE_DIR}/resources/profiles/sim.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/coilpilot/profiles)
install(FILES ${PROJECT_SOURCE_DIR}/resources/landmarks/sample-annulus.csv
              ${PROJECT_SOURCE_DIR}/tests/data/anatomy/annulus-slicer5.mrk.json
              ${PROJECT_SOURCE_DIR}/tests/data/anatomy/annulus-v52.fcsv
        DESTINATION ${CMAKE_INSTALL_DATADIR}/coilpilot/landmarks)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/coilpilot RENAME copyright)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/coilpilot)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/guide/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/coilpilot/guide)

# The man page and the bash completion, made by the built binary from the command line's one
# declaration (app/commands/commandhelp.h), so that they never drift from the parser.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.1 ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.bash-completion
    COMMAND coilpilot help --man > ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.1
    COMMAND coilpilot help --completion > ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.bash-completion
    DEPENDS coilpilot
    COMMENT "coilpilot(1) and the bash completion, from the command line's declaration")
add_custom_target(coilpilot_manual ALL
    DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.1 ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.bash-completion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/coilpilot.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME coilpilot)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME coilpilot)
set(CPACK_PACKAGE_VENDOR "CoilPilot")
set(CPACK_PACKAGE_CONTACT "CoilPilot developers <dev@coilpilot.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${PROJECT_HOMEPAGE_URL}")
# Qt's plugins (platforms, SQLite for the session files) are loaded at run time, not
# linked: name them. Qt's own translations (standard buttons, file dialogs in German and
# Spanish) are welcome but not needed; the console's are built into the binary.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, libqt6svg6, libqt6sql6-sqlite")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-translations-l10n")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${PROJECT_DESCRIPTION}
 The bench console for a stacked balloon actuator that implants coiled anchors: landmark
 import from 3D Slicer, closed-loop path tracing, keyboard contact, torque-watched
 implantation and photo measurement, on a simulated bench by default.")
include(CPack)
