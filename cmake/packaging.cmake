# The installed layout and the Debian package (`cd build && cpack -G DEB`, docs/operations.md):
# /usr/bin/lass, the dashboard in /usr/share/lass/web, the built-in data in /usr/share/lass/data
# (where the binary looks beside itself, api/install_paths.h), the systemd unit and
# /etc/default/lass. Depends is computed from the binary's shared libraries (dpkg-shlibdeps).
include(GNUInstallDirs)

install(TARGETS lass RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The dashboard as `lass serve` serves it: index.html and the bundle web/dist (app.js, app.css),
# built by the web_bundle target; no sources, tests or npm packages.
install(FILES ${CMAKE_SOURCE_DIR}/web/index.html DESTINATION ${CMAKE_INSTALL_DATADIR}/lass/web)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/web/dist DESTINATION ${CMAKE_INSTALL_DATADIR}/lass/web
        OPTIONAL)
# What api/vehicle_json.cpp and api/sites_json.cpp read, with the provenance beside it.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/vehicles ${CMAKE_SOURCE_DIR}/data/sites
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lass/data)
# Absolute: the package's own places, whatever the prefix.
install(FILES ${CMAKE_SOURCE_DIR}/packaging/lass.service DESTINATION /lib/systemd/system)
# Holds the token when one is set: readable by root only (systemd reads it before it drops to
# the `lass` user).
install(FILES ${CMAKE_SOURCE_DIR}/packaging/default/lass DESTINATION /etc/default
        PERMISSIONS OWNER_READ OWNER_WRITE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lass)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "LASS maintainers <lass@localhost>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "LASS maintainers <lass@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Launch and Abort Simulation for Spacecraft: 6-DOF simulation service")
# The control file's long description (CPack puts the summary above it and indents it).
set(CPACK_PACKAGE_DESCRIPTION
    "LASS flies the launch, the aborts and their sweeps of a two-stage reusable
launch vehicle (D2-118387-1A) and serves them over an HTTP/JSON API with
live WebSocket telemetry, a browser dashboard and a SQLite run archive.
The lass.service unit runs it as the system user lass.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lass_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")  # postinst; the libraries' are appended
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_SOURCE_DIR}/packaging/debian/postinst ${CMAKE_SOURCE_DIR}/packaging/debian/prerm
    ${CMAKE_SOURCE_DIR}/packaging/debian/postrm ${CMAKE_SOURCE_DIR}/packaging/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
# cpack installs what is built; it does not build the tree again (build first, then cpack).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)
