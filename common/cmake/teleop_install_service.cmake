# Install-time part of one service's component (run by `cmake --install` and by CPack, which
# installs with the prefix /usr into a staging DESTDIR): its default config, its systemd unit
# written with the paths of this install, its data. Set before including: TELEOP_SERVICE,
# TELEOP_SOURCE_DIR.
set(prefix "${CMAKE_INSTALL_PREFIX}")
if(prefix MATCHES "^/usr/?$")
  set(ETC "/etc/teleop")  # FHS: a /usr install keeps its config in /etc
else()
  set(ETC "${prefix}/etc/teleop")
endif()
set(BIN "${prefix}/bin")
set(SHARE "${prefix}/share/teleop/${TELEOP_SERVICE}")
# file(INSTALL) applies $DESTDIR itself; configure_file does not.
set(root "$ENV{DESTDIR}")
file(INSTALL "${TELEOP_SOURCE_DIR}/deploy/config/${TELEOP_SERVICE}.yaml" DESTINATION "${ETC}")
configure_file("${TELEOP_SOURCE_DIR}/deploy/systemd/teleop-${TELEOP_SERVICE}.service.in"
  "${root}${prefix}/lib/systemd/system/teleop-${TELEOP_SERVICE}.service" @ONLY)
message(STATUS "Installing: ${root}${prefix}/lib/systemd/system/teleop-${TELEOP_SERVICE}.service")
# Both services' default configs name deploy/scenarios/... and deploy/worlds/... relative to
# the working directory (the unit's WorkingDirectory=@SHARE@).
file(INSTALL "${TELEOP_SOURCE_DIR}/deploy/scenarios" "${TELEOP_SOURCE_DIR}/deploy/worlds"
  DESTINATION "${SHARE}/deploy")
# The vehicle's MuJoCo models and its overlay (deploy/config/vehicle_mujoco.yaml names them
# relative to the working directory too).
if(TELEOP_SERVICE STREQUAL "vehicle")
  file(INSTALL "${TELEOP_SOURCE_DIR}/deploy/mujoco" DESTINATION "${SHARE}/deploy")
  file(INSTALL "${TELEOP_SOURCE_DIR}/deploy/config/vehicle_mujoco.yaml" DESTINATION "${SHARE}/deploy/config")
endif()
file(INSTALL "${TELEOP_SOURCE_DIR}/deploy/plot/figures.py" DESTINATION "${SHARE}"
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
