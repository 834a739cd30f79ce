# What `cmake --install` puts where, per component, and the CMake package a driver finds with
# find_package(teleop CONFIG REQUIRED). Components (one Debian package each, see
# TeleopPackaging.cmake):
#   station  teleop-station, its default config, its systemd unit, scenarios + worlds, figures.py
#   vehicle  teleop-vehicle, the same for the vehicle
#   tools    teleop-log, teleop-identify, teleop-linkcheck
#   sdk      <teleop/driver_abi.h> and the CMake package (teleop::driver_abi)
# Default configs go to <prefix>/etc/teleop, and to /etc/teleop when the prefix is /usr (the
# FHS rule; the Debian packages install under /usr); data to <prefix>/share/teleop/<service>.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TELEOP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/teleop)

# ---- sdk: the plugin ABI header and the exported target
install(FILES ${PROJECT_SOURCE_DIR}/common/devices/plugin/include/teleop/driver_abi.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/teleop COMPONENT sdk)
install(TARGETS teleop_driver_abi EXPORT teleopTargets COMPONENT sdk)
set_target_properties(teleop_driver_abi PROPERTIES EXPORT_NAME driver_abi)
install(EXPORT teleopTargets NAMESPACE teleop:: DESTINATION ${TELEOP_CMAKE_DIR} COMPONENT sdk)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/teleop-config.cmake.in
  ${PROJECT_BINARY_DIR}/teleop-config.cmake INSTALL_DESTINATION ${TELEOP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/teleop-config-version.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/teleop-config.cmake ${PROJECT_BINARY_DIR}/teleop-config-version.cmake
  DESTINATION ${TELEOP_CMAKE_DIR} COMPONENT sdk)

# ---- station / vehicle: executables are installed by services/<name>/CMakeLists.txt; the
# rest at install time, so the unit names the paths of the actual prefix.
foreach(service station vehicle)
  install(CODE "set(TELEOP_SERVICE ${service})
    set(TELEOP_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
    include(\"${CMAKE_CURRENT_LIST_DIR}/teleop_install_service.cmake\")" COMPONENT ${service})
endforeach()
