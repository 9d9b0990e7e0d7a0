# `cmake --install BUILD --prefix P` (docs/install.md): the binaries in P/bin, their data in
# P/share/dockpilot laid out as in the source tree (io::data_dir() finds it relative to the
# executable, so the prefix can be moved), and the core library with its headers and an exported
# CMake package (find_package(dockpilot) -> dockpilot::core). CPack makes the Debian package from
# the same rules (packaging/, DOCKPILOT_INSTALL_SYSTEM_FILES adds /etc and the systemd unit).
include(CMakePackageConfigHelpers)
set(DOCKPILOT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/dockpilot)
set(DOCKPILOT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dockpilot)

install(TARGETS dockpilot dockpilotd dockpilot-trucksim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The schemas, the OpenAPI description and the DBC (api/), the SQLite migrations, the selector
# and the daemon's seed scenes (data/), the example configurations (their relative paths hold in
# share/dockpilot as in the checkout), the standard scene set and the built HMI.
install(DIRECTORY api migrations data config DESTINATION ${DOCKPILOT_INSTALL_DATADIR})
install(DIRECTORY tests/data/scenarios/standard
        DESTINATION ${DOCKPILOT_INSTALL_DATADIR}/tests/data/scenarios)
if(TARGET hmi)
  install(DIRECTORY web/dist DESTINATION ${DOCKPILOT_INSTALL_DATADIR}/web)
endif()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(TARGETS dockpilot_core EXPORT dockpilotTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/dockpilot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING
        PATTERN "*.hpp")
install(EXPORT dockpilotTargets NAMESPACE dockpilot:: DESTINATION ${DOCKPILOT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/dockpilotConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/dockpilotConfig.cmake
                              INSTALL_DESTINATION ${DOCKPILOT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dockpilotConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dockpilotConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dockpilotConfigVersion.cmake
        DESTINATION ${DOCKPILOT_INSTALL_CMAKEDIR})

# System files of the Debian package (packaging/build_deb.sh configures with this ON and prefix
# /usr): absolute destinations, so off for `cmake --install --prefix P`.
option(DOCKPILOT_INSTALL_SYSTEM_FILES
       "Install /etc/dockpilot/dockpilotd.json and the systemd unit (the Debian package)" OFF)
if(DOCKPILOT_INSTALL_SYSTEM_FILES)
  # /etc/dockpilot/dockpilotd.json: the example configuration with its data paths pointing into
  # the installed share/dockpilot (derived at configure time, so it follows the example file).
  set(_example ${PROJECT_SOURCE_DIR}/config/dockpilotd.example.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_example})
  file(READ ${_example} _config)
  # The database is state, not data: the service's StateDirectory, not share/dockpilot.
  string(REPLACE "\"../dockpilot.db\"" "\"/var/lib/dockpilot/dockpilot.db\"" _config "${_config}")
  string(REPLACE "\"../" "\"${CMAKE_INSTALL_FULL_DATADIR}/dockpilot/" _config "${_config}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/packaging/dockpilotd.json "${_config}")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/packaging/dockpilotd.json DESTINATION /etc/dockpilot
          PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ)
  configure_file(packaging/dockpilotd.service.in ${CMAKE_CURRENT_BINARY_DIR}/packaging/dockpilotd.service
                 @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/packaging/dockpilotd.service
          DESTINATION /lib/systemd/system)
endif()

include(packaging/DebianPackage.cmake)
