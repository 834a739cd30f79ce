# teleop::runtime: the real-time runner (1 kHz absolute-deadline thread, the DDS inbox/outbox
# boundary) and the lockstep runner (one process, virtual clock, no threads).
teleop_add_library(runtime
  SOURCES realtime_loop.cpp dds_bridge.cpp lockstep_runner.cpp
  PUBLIC_DEPS teleop::transport teleop::safety teleop::link teleop::passivity teleop::station teleop::vehicle
              teleop::sim teleop::msgs Threads::Threads)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(runtime_realtime_test SOURCES test/realtime_test.cpp LIBS teleop::runtime)
  teleop_add_gtest(runtime_inbox_test SOURCES test/inbox_test.cpp LIBS teleop::runtime)
  teleop_add_gtest(lockstep_test
    SOURCES test/lockstep_test.cpp
    LIBS teleop::runtime LABELS integration TIMEOUT 300)
endif()
teleop_add_benchmark(lockstep_bench GOOGLE SOURCES bench/lockstep_bench.cpp LIBS teleop::runtime)
