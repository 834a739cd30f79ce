# The station on a SpaceMouse (stand-in spacenavd, real libspnav) driving a vehicle over real
# DDS (domain 151), ~6 s.
add_test(NAME devices_spacenav_e2e
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spacenav_e2e.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/spacenav_e2e 151)
set_tests_properties(devices_spacenav_e2e PROPERTIES TIMEOUT 90 LABELS "devices;integration")

# Start-up errors of the real backends through the services: exit code 2 and the message (~1 s).
add_test(NAME devices_startup_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup_errors.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/devices_startup_errors)
set_tests_properties(devices_startup_errors PROPERTIES TIMEOUT 60 LABELS devices)

# A spacenavd that hangs up during the handshake (4 points): exit code 2 and the message (~2 s).
add_test(NAME devices_spacenav_handshake_hangup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spacenav_handshake_hangup.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/devices_spacenav_handshake_hangup)
set_tests_properties(devices_spacenav_handshake_hangup PROPERTIES TIMEOUT 60 LABELS devices)
