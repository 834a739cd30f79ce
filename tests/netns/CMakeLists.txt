# Two hosts on one machine (label netns): station and vehicle in two network namespaces
# joined by a veth, over the two-machine configs. Needs root; skipped (exit 77) otherwise.
# Each pair uses its own domain id and its own namespaces, so they cannot cross; they are
# QUIET (TeleopHelpers.cmake): never two side by side, nor beside another 1 kHz pair.
# station:vehicle:domain[:config suffix]. The last one runs the other mixed direction with
# the network set up by vendor XML (deploy/config/*_two_machines_xml.yaml, deploy/dds/).
# The pass/fail of a pair, from the services' typed exit summaries.
add_executable(netns_summary_check netns_summary_check.cpp)
target_link_libraries(netns_summary_check PRIVATE teleop::node)
target_compile_options(netns_summary_check PRIVATE ${TELEOP_WARNINGS})
add_dependencies(netns_summary_check teleop-station teleop-vehicle)

set(_netns_pairs "fastdds:fastdds:11" "cyclonedds:cyclonedds:12" "fastdds:cyclonedds:13"
                 "cyclonedds:fastdds:14:_xml")
foreach(_pair IN LISTS _netns_pairs)
  string(REPLACE ":" ";" _p "${_pair}")
  list(GET _p 0 _station)
  list(GET _p 1 _vehicle)
  list(GET _p 2 _domain)
  set(_suffix "")
  list(LENGTH _p _n)
  if(_n GREATER 3)
    list(GET _p 3 _suffix)
  endif()
  set(_name netns_two_hosts${_suffix}_${_station}_${_vehicle})
  add_test(NAME ${_name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_pair_test.sh ${PROJECT_BINARY_DIR}
                   ${_station} ${_vehicle} ${_domain} ${_suffix})
  set_tests_properties(${_name} PROPERTIES LABELS "netns" TIMEOUT 90 SKIP_RETURN_CODE 77)
  teleop_mark_quiet(${_name})  # two 1 kHz services and their veth softirqs
endforeach()
