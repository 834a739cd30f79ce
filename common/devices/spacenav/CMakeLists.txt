# The SpaceMouse backend: libspnav (Debian libspnav-dev) talking to spacenavd. Only this target
# links libspnav.
find_library(SPNAV_LIBRARY NAMES spnav REQUIRED)
find_path(SPNAV_INCLUDE_DIR spnav.h REQUIRED)
teleop_add_library(spacenav
  SOURCES spacenav_device.cpp
  PUBLIC_DEPS teleop::devices teleop::config
  PRIVATE_DEPS ${SPNAV_LIBRARY} Threads::Threads)
target_include_directories(teleop_spacenav PRIVATE ${SPNAV_INCLUDE_DIR})
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
