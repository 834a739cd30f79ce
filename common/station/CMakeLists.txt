teleop_add_library(station SOURCES station_core.cpp PUBLIC_DEPS teleop::control teleop::msgs)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
