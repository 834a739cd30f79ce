# The SpaceMouse backend: libspnav (Debian libspnav-dev) talking to spacenavd. Only this target
# links libspnav.
find_library(SPNAV_LIBRARY NAMES spnav REQUIRED)
find_path(SPNAV_INCLUDE_DIR spnav.h REQUIRED)
teleop_add_library(spacenav
  SOURCES spacenav_device.cpp
  PUBLIC_DEPS teleop::devices teleop::config teleop::runtime  # runtime/triple_buffer.hpp
  PRIVATE_DEPS ${SPNAV_LIBRARY} Threads::Threads)
target_include_directories(teleop_spacenav PRIVATE ${SPNAV_INCLUDE_DIR})
# The registry (teleop::devices, registry.cpp) lists this backend: a cycle between static
# libraries, which CMake links as such.
target_link_libraries(teleop_devices PRIVATE teleop_spacenav)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
