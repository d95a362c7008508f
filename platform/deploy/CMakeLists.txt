# Packaging: a Debian package (CPack DEB) of the executables, the default configuration under
# /etc and the systemd units, for the architecture being built (amd64 natively, arm64 with the
# aarch64 preset). `cpack -G DEB` in the build directory writes midaas_<version>_<arch>.deb.
# Included from the top level after every executable's folder.
include(GNUInstallDirs)
foreach(program midaas-fcs midaas-plant midaas)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/fcs/config/fcs.json
              ${CMAKE_CURRENT_SOURCE_DIR}/etc/cyclonedds.xml
        DESTINATION /etc/midaas)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/etc/midaas.default DESTINATION /etc/default
        RENAME midaas)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/systemd/midaas-fcs.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/midaas-plant.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/midaas-can.service
        DESTINATION /lib/systemd/system)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/midaas-can-up DESTINATION lib/midaas)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plant_sim/node/scenarios/ DESTINATION share/midaas/scenarios
        FILES_MATCHING PATTERN "*.json")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/README.md DESTINATION share/doc/midaas RENAME deploy.md)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME midaas)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "MIDAAS flight software <midaas@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "MIDAAS adaptive aeroservoelastic flight-control runtime (flight computer, plant node, CLI)")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# CPack asks dpkg for the architecture, which is the build host's: name the target's.
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "x86_64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()
# Depends: the executables' shared libraries (dpkg-shlibdeps, which finds the arm64 ones through
# the multiarch packages too), and ip for midaas-can-up.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iproute2")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, rt-tests")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles
                                       ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
