# The Debian package (`cpack -G DEB` in a build configured by packaging/build_deb.sh): everything
# `cmake --install` puts in the prefix (/usr), plus /etc/dockpilot/dockpilotd.json (a conffile),
# the systemd unit and the dockpilot system user (created by postinst).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dockpilot)
set(CPACK_PACKAGE_VENDOR "DockPilot")
set(CPACK_PACKAGE_CONTACT "DockPilot maintainers <dockpilot@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Autonomous parking of tractor + semi-trailer: daemon, CLI and simulated truck")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "dockpilotd (REST/WebSocket API, planner pool, 100 Hz control loop, CAN, HMI), the "
       "dockpilot CLI, dockpilot-trucksim, the schemas, migrations, DBC and default scenes, and "
       "the core planning library with its headers and CMake package (find_package(dockpilot)).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Runtime libraries from the binaries' NEEDED entries (dpkg-shlibdeps); passwd for useradd in
# postinst (not in a minbase system's essential set).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, python3")
file(WRITE ${CMAKE_BINARY_DIR}/packaging/conffiles "/etc/dockpilot/dockpilotd.json\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/packaging/conffiles
    ${PROJECT_SOURCE_DIR}/packaging/postinst ${PROJECT_SOURCE_DIR}/packaging/prerm
    ${PROJECT_SOURCE_DIR}/packaging/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
