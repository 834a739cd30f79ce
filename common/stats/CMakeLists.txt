# teleop::stats: percentiles (exact, percentiles.hpp) and the streaming log-spaced histogram
# (histogram.hpp) every summary, tool and benchmark uses.
teleop_add_library(stats INTERFACE)
if(TELEOP_BUILD_TESTS)
  # The allocation guard replaces the global operator new of this binary.
  teleop_add_gtest(stats_histogram_test SOURCES test/histogram_test.cpp ../vehicle/test/alloc_guard.cpp
                   LIBS teleop::stats LABELS unit TIMEOUT 60)
  # The guard is a test helper of the vehicle folder, included as "vehicle/test/...".
  target_include_directories(stats_histogram_test PRIVATE ${PROJECT_SOURCE_DIR}/common)
endif()
