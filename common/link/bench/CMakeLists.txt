teleop_add_benchmark(link_release_lateness_bench SOURCES release_lateness_bench.cpp
  LIBS teleop::link teleop::stats)
