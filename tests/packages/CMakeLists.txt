# The Debian packages (cpack, dpkg-deb) and the packaged pair over real DDS (domain 150).
# ~15-25 s: cpack with dpkg-shlibdeps dominates.
add_test(NAME packages_station_vehicle
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packages_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/packages_test 150)
set_tests_properties(packages_station_vehicle PROPERTIES TIMEOUT 180 LABELS packages)
