# DDS Security suite: credentials made at run time by deploy/security/make_security.sh, the
# real services and an intruder/control peer (security_peer) over loopback, domains 40-59.
# One executable; each ctest entry runs one gtest filter so the runs spread over cores.

add_executable(security_peer security_peer.cpp)
target_link_libraries(security_peer PRIVATE teleop::transport teleop::config)
target_compile_options(security_peer PRIVATE ${TELEOP_WARNINGS})

add_executable(security_test security_support.cpp security_config_test.cpp secure_pair_test.cpp
               authentication_report_test.cpp)
target_link_libraries(security_test PRIVATE teleop_integration_harness teleop::config teleop::transport
                      GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(security_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(security_test teleop-station teleop-vehicle teleop-linkcheck security_peer)

# security_add_test(<name> FILTER <gtest filter> [TIMEOUT s])
function(security_add_test name)
  teleop_add_gtest_case(${name} security_test LABELS security ${ARGN})
endfunction()

# ~2 s: config section, Cyclone XML, a service refusing a missing document.
security_add_test(security_config FILTER SecurityConfig.*:CycloneSecurityXml.*:SecureServiceConfig.*)
# ~8 s each: a secure station/vehicle pair arms and teleoperates.
foreach(pair fastdds_vehicle_fastdds cyclonedds_vehicle_cyclonedds cyclonedds_vehicle_fastdds)
  security_add_test(security_pair_station_${pair} FILTER VendorPairs/SecurePair.*/station_${pair})
endforeach()
# ~7 s: the other mixed assignment hits a known vendor interop bug and never authenticates.
security_add_test(security_pair_station_fastdds_vehicle_cyclonedds_known_failure
                  FILTER SecurePairKnownInterop.*)
# ~8 s each: a Fast DDS participant beside a Cyclone peer of the same vehicle. It reports the
# peer within the authentication timeout exactly when it holds the identity with the lower
# GUID prefix (make_security.sh's mixed_vendors.txt); with station-2 it authenticates.
foreach(identity station_1 vehicle_2 station_2)
  security_add_test(security_authentication_report_fastdds_${identity}
                    FILTER MixedPairs/SecureAuthenticationReport.*/fastdds_${identity})
endforeach()
# ~12 s each: four intruders beside a secure pair, then a control peer.
foreach(v fastdds cyclonedds)
  security_add_test(security_intruders_${v} FILTER Vendors/Intruders.*/${v})
endforeach()
# ~4 s each: teleop-linkcheck between the station's and the vehicle's identities.
foreach(v fastdds cyclonedds)
  security_add_test(security_linkcheck_${v} FILTER Vendors/SecureLinkcheck.*/${v})
endforeach()
