# Fault suite (issue "Reliability and security"): real teleop-station / teleop-vehicle
# processes over real DDS (loopback), one fault each, asserting the safe state and the
# counters. DDS domains 20..39, one per case. One executable; each ctest entry runs one gtest
# filter so the cases spread over cores; timing-sensitive ones are RUN_SERIAL. Label "fault".
# The whole label takes ~1.7 min on 2 cores (measured: 100 s with ctest -j2).

# A station or vehicle impostor on the neutral transport API: clock-jumping stamps, rogue References.
add_executable(fault_fake_peer fake_peer.cpp)
target_link_libraries(fault_fake_peer PRIVATE teleop::transport teleop::test_support)
target_compile_options(fault_fake_peer PRIVATE ${TELEOP_WARNINGS})

# Records a counter and announces every flush, to be SIGKILLed at random times.
add_executable(fault_record_writer record_writer.cpp)
target_link_libraries(fault_record_writer PRIVATE teleop::log)
target_compile_options(fault_record_writer PRIVATE ${TELEOP_WARNINGS})

add_executable(fault_test outage_test.cpp kill_restart_test.cpp clock_jump_test.cpp rogue_reference_test.cpp
               malformed_payload_test.cpp recording_kill_test.cpp log_failure_test.cpp)
target_include_directories(fault_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fault_test PRIVATE teleop_integration_harness GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(fault_test PRIVATE ${TELEOP_WARNINGS})
target_compile_definitions(fault_test PRIVATE
  FAULT_FAKE_PEER="$<TARGET_FILE:fault_fake_peer>"
  FAULT_RECORD_WRITER="$<TARGET_FILE:fault_record_writer>"
  FAULT_ROGUE_WRITER="$<TARGET_FILE:dds_rogue_writer>"
  FAULT_TELEOP_LOG="$<TARGET_FILE:teleop-log>")
add_dependencies(fault_test teleop-station teleop-vehicle teleop-log dds_rogue_writer fault_fake_peer
                 fault_record_writer)

# fault_add_test(<name> FILTER <gtest filter> [TIMEOUT s] [RUN_SERIAL])
function(fault_add_test name)
  teleop_add_gtest_case(${name} fault_test LABELS fault ${ARGN})
endfunction()

# Watchdog and fade timings (100 ms bounds): RUN_SERIAL. ~10 s and ~18 s.
fault_add_test(fault_outage_150ms FILTER Outages/LinkOutage.*/outage_150ms RUN_SERIAL)
fault_add_test(fault_outage_5s FILTER Outages/LinkOutage.*/outage_5s RUN_SERIAL)
# ~11 s each: kill -9, the peer's watchdog, restart, re-arm.
fault_add_test(fault_kill_station FILTER KillRestart.Station RUN_SERIAL)
fault_add_test(fault_kill_vehicle FILTER KillRestart.Vehicle RUN_SERIAL)
# ~6 s each: the sender's stamps jump by +-1 h, then it goes silent.
fault_add_test(fault_clock_jump_vehicle_fastdds FILTER ClockJump/ClockJump.WatchdogUsesItsOwnClock/receiver_fastdds RUN_SERIAL)
fault_add_test(fault_clock_jump_vehicle_cyclonedds FILTER ClockJump/ClockJump.WatchdogUsesItsOwnClock/receiver_cyclonedds RUN_SERIAL)
# ~5 s each: the same at the station's feedback watchdog (a vehicle impostor's stamps jump).
fault_add_test(fault_clock_jump_station_fastdds FILTER ClockJump/ClockJump.StationFeedbackWatchdogUsesItsOwnClock/receiver_fastdds RUN_SERIAL)
fault_add_test(fault_clock_jump_station_cyclonedds FILTER ClockJump/ClockJump.StationFeedbackWatchdogUsesItsOwnClock/receiver_cyclonedds RUN_SERIAL)
# ~8 s each: a second writer sends valid and invalid References during a session.
fault_add_test(fault_rogue_vehicle_cyclonedds FILTER Rogue/RogueReferences.*/vehicle_cyclonedds)
fault_add_test(fault_rogue_vehicle_fastdds FILTER Rogue/RogueReferences.*/vehicle_fastdds)
# ~8 s each: malformed payloads at a running vehicle, per vendor.
fault_add_test(fault_malformed_vehicle_fastdds FILTER Malformed/MalformedPayload.*/vehicle_fastdds)
fault_add_test(fault_malformed_vehicle_cyclonedds FILTER Malformed/MalformedPayload.*/vehicle_cyclonedds)
# ~8 s: SIGKILL while recording, several seeds; recover.
fault_add_test(fault_recording_kill FILTER RecordingKill.*)
# ~5 s each: a log that cannot be opened, a log on a full disk.
fault_add_test(fault_log_unwritable FILTER LogFailure.*)
