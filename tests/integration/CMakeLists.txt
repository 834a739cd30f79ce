# Acceptance tests of the two services: real teleop-station / teleop-vehicle processes over
# real DDS (loopback), one DDS domain per test (60..99) so ctest -j can run them side by side.
# One executable; each ctest entry runs one gtest filter so the long runs spread over cores.

add_library(teleop_integration_harness STATIC harness.cpp)
target_include_directories(teleop_integration_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_integration_harness PUBLIC teleop::test_support teleop::log teleop::msgs teleop::node Eigen3::Eigen
                      GTest::gtest)
target_compile_options(teleop_integration_harness PRIVATE ${TELEOP_WARNINGS})

add_executable(integration_test pair_test.cpp station_kill_test.cpp vehicle_kill_test.cpp two_pairs_test.cpp
               lifecycle_test.cpp)
target_link_libraries(integration_test PRIVATE teleop_integration_harness GTest::gtest GTest::gtest_main
                      Threads::Threads)
target_compile_options(integration_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(integration_test teleop-station teleop-vehicle)

# integration_add_test(<name> FILTER <gtest filter> [TIMEOUT s] [RUN_SERIAL])
function(integration_add_test name)
  teleop_add_gtest_case(${name} integration_test LABELS integration ${ARGN})
endfunction()

# Timing-sensitive runs (steady contact force, 100 ms watchdogs, log flush bound) are
# RUN_SERIAL: on 2 cores a parallel build/test can deschedule a 1 kHz loop for > 100 ms.
# ~23 s each (up to twice that if a stall disturbs the push and the run is repeated).
foreach(pair fastdds_vehicle_fastdds cyclonedds_vehicle_cyclonedds fastdds_vehicle_cyclonedds
             cyclonedds_vehicle_fastdds)
  integration_add_test(integration_push_and_slide_station_${pair}
                       FILTER VendorPairs/PushAndSlide.*/station_${pair} TIMEOUT 120 RUN_SERIAL)
endforeach()
# ~7 s: kill -9 the station, hold, restart, re-arm.
integration_add_test(integration_station_kill FILTER StationKill.* RUN_SERIAL)
# ~12 s: kill -9 the vehicle in contact; its log, the station's safe state.
integration_add_test(integration_vehicle_kill FILTER VehicleKill.* RUN_SERIAL)
# ~8 s: four processes, two pairs, one domain.
integration_add_test(integration_two_pairs FILTER TwoPairsOneDomain.*)
# ~1 s: bad configs; ~5 s each: SIGINT / SIGTERM mid-run.
integration_add_test(integration_bad_config FILTER Services/BadConfigExits.*)
integration_add_test(integration_stop_station_sigint FILTER Signals/StopCleanly.*/station_sigint*)
integration_add_test(integration_stop_station_sigterm FILTER Signals/StopCleanly.*/station_sigterm*)
