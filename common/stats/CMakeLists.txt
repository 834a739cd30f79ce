# teleop::stats: percentiles (exact, percentiles.hpp) and the streaming log-spaced histogram
# (histogram.hpp) every summary, tool and benchmark uses.
teleop_add_library(stats INTERFACE)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(stats_histogram_test SOURCES test/histogram_test.cpp
                   LIBS teleop::stats teleop::alloc_guard LABELS unit TIMEOUT 60)
endif()
