# What `cmake --install` puts under the prefix (/usr/local by default) and what the Debian
# package (deploy/package.sh, CPack) holds. The layout is the one devre/runtime/install.h reads,
# also in the build tree:
#   bin/devre
#   share/devre/console/  the console's page      share/devre/{scenarios,worlds}/  shipped data
#   lib/systemd/system/   devre-site@, devre-discovery@
#   share/bash-completion/completions/devre
#   /etc/devre/devre.env  (prefix /usr or /usr/local; PREFIX/etc/devre otherwise)
include(GNUInstallDirs)

# The build tree has the install layout: its share/devre/ holds the page (bridge/web) and links
# to the source tree's scenarios and worlds, so a built devre finds its data the same way.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/devre)
foreach(dir scenarios worlds)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${dir} ${CMAKE_BINARY_DIR}/share/devre/${dir} SYMBOLIC)
endforeach()

install(TARGETS devre RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/devre/console DESTINATION ${CMAKE_INSTALL_DATADIR}/devre OPTIONAL)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_SOURCE_DIR}/worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/devre)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/systemd/devre-site@.service ${CMAKE_SOURCE_DIR}/deploy/systemd/devre-discovery@.service
        DESTINATION lib/systemd/system)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/completion/devre.bash RENAME devre
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# The units read /etc/devre/devre.env whatever the prefix (/usr, /usr/local); under another
# prefix (a throw-away one) PREFIX/etc/devre. Decided at install time, when the prefix is known;
# an existing file is the lab's own and is left alone.
set(DEVRE_ENV_FILE ${CMAKE_SOURCE_DIR}/deploy/systemd/devre.env)
string(CONFIGURE [[
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" OR CMAKE_INSTALL_PREFIX STREQUAL "/usr/local")
    set(devre_etc "/etc/devre")
  else()
    set(devre_etc "${CMAKE_INSTALL_PREFIX}/etc/devre")
  endif()
  if(NOT EXISTS "$ENV{DESTDIR}${devre_etc}/devre.env")  # file(INSTALL) adds DESTDIR itself
    file(INSTALL "@DEVRE_ENV_FILE@" DESTINATION "${devre_etc}")
  endif()
]] devre_etc_code @ONLY)
install(CODE "${devre_etc_code}")

# The Debian package: deploy/package.sh runs cpack on this build. Installed under /usr; Depends
# computed by dpkg-shlibdeps from the executable (runtime libraries only).
#
# Installing and packaging never build: deploy/setup.sh and deploy/package.sh build what they
# install first. Otherwise cpack's "preinstall" builds the whole tree, and did so under the test
# suite (install_test packages this build): executables relinked while other tests ran them
# (crash_restart_test's components failing to start, "execve: Permission denied").
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME devre)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "DEVRE")
set(CPACK_PACKAGE_CONTACT "DEVRE developers <devre@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEVRE: develop underwater-robot software against real, virtual or mixed devices")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "DEVRE: develop underwater-robot software against real, virtual or mixed devices
 Every sensor, actuator, the dynamics engine, the world and sonar service and each control
 layer is its own DDS participant. A scenario says which devices are real and which are
 simulated; the same control code drives the vehicle, its simulation, or a mix. This package
 holds the devre command, its data (the console's page, example scenarios and worlds) and the
 systemd units that start a site of a lab (devre-site@SITE).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR ON)  # installs with DESTDIR=staging and the prefix /usr: /etc stays /etc
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fastdds-tools")
set(CPACK_STRIP_FILES ON)
# /etc/devre/devre.env is the lab's: kept on upgrade (a conffile); the units known to systemd.
configure_file(${CMAKE_SOURCE_DIR}/deploy/debian/postinst ${CMAKE_BINARY_DIR}/deb/postinst COPYONLY)
file(WRITE ${CMAKE_BINARY_DIR}/deb/conffiles "/etc/devre/devre.env\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/deb/conffiles ${CMAKE_BINARY_DIR}/deb/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
