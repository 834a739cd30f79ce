# teleop::link: the user-space impairment layer (delay, jitter, loss, duplicate, reorder,
# outages) as a pure model plus Publisher/Subscriber decorators over any transport backend.
teleop_add_library(link
  SOURCES impairment_config.cpp impairment_model.cpp
  PUBLIC_DEPS teleop::transport teleop::config Threads::Threads)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(TELEOP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
