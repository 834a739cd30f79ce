# Debian packages with CPack, one per install component (TeleopInstall.cmake):
#   cmake --build build && (cd build && cpack)     # -> build/teleop-{station,vehicle,tools,dev}_<v>_<arch>.deb
#   apt install ./teleop-vehicle_*.deb && systemctl start teleop-vehicle
# Dependencies on Debian's libraries (Fast DDS, Cyclone DDS, yaml-cpp, libspnav, ...) come from
# dpkg-shlibdeps (dpkg-dev); the default configs under /etc/teleop are conffiles (an edited
# config survives an upgrade).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME teleop)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "teleop maintainers <teleop@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "6-DoF bilateral teleoperation of an omnidirectional aerial vehicle over DDS")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL station vehicle tools sdk)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <package>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)

set(CPACK_DEBIAN_STATION_PACKAGE_NAME teleop-station)
set(CPACK_COMPONENT_STATION_DESCRIPTION "teleop station service: haptic device (simulated, SpaceMouse, plugin), rate control, feedback")
set(CPACK_DEBIAN_STATION_PACKAGE_SUGGESTS spacenavd)
set(CPACK_DEBIAN_VEHICLE_PACKAGE_NAME teleop-vehicle)
set(CPACK_COMPONENT_VEHICLE_DESCRIPTION "teleop vehicle service: impedance control, platform (simulated or plugin bridge)")
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME teleop-tools)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION "teleop tools: teleop-log, teleop-identify, teleop-linkcheck")
set(CPACK_DEBIAN_SDK_PACKAGE_NAME teleop-dev)
set(CPACK_COMPONENT_SDK_DESCRIPTION "teleop driver SDK: <teleop/driver_abi.h> and the CMake package (find_package(teleop))")
set(CPACK_DEBIAN_SDK_PACKAGE_ARCHITECTURE all)

foreach(service station vehicle)
  string(TOUPPER ${service} SERVICE)
  set(control ${PROJECT_BINARY_DIR}/packaging/${service})
  file(WRITE ${control}/conffiles "/etc/teleop/${service}.yaml\n")
  configure_file(${PROJECT_SOURCE_DIR}/deploy/packaging/postinst.in ${control}/postinst @ONLY)
  file(CHMOD ${control}/postinst PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
       WORLD_READ WORLD_EXECUTE)
  set(CPACK_DEBIAN_${SERVICE}_PACKAGE_CONTROL_EXTRA "${control}/conffiles;${control}/postinst")
endforeach()

include(CPack)
