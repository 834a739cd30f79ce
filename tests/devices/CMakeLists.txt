# The station on a SpaceMouse (stand-in spacenavd, real libspnav) driving a vehicle over real
# DDS (domain 151), ~6 s.
add_test(NAME devices_spacenav_e2e
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spacenav_e2e.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/spacenav_e2e 151)
set_tests_properties(devices_spacenav_e2e PROPERTIES TIMEOUT 90 LABELS "devices;integration")
