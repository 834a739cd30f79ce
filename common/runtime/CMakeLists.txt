# teleop::runtime. lockstep_*: the one-process virtual-clock runner (engineer "core").
# The real-time runner may add its sources to this list.
teleop_add_library(runtime
  SOURCES lockstep_runner.cpp
  PUBLIC_DEPS teleop::station teleop::vehicle teleop::sim teleop::msgs)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(lockstep_test
    SOURCES test/lockstep_test.cpp
    LIBS teleop::runtime LABELS integration TIMEOUT 300)
endif()
teleop_add_benchmark(lockstep_bench GOOGLE SOURCES bench/lockstep_bench.cpp LIBS teleop::runtime)
