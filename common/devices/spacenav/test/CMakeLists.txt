teleop_add_gtest(spacenav_device_test
  SOURCES spacenav_device_test.cpp spacenavd_stand_in.cpp
  LIBS teleop::spacenav teleop::test_support TIMEOUT 60)
# For end-to-end runs (tests/devices/spacenav_e2e.sh): the stand-in as a program.
add_executable(spacenavd_stand_in spacenavd_stand_in_main.cpp spacenavd_stand_in.cpp)
target_link_libraries(spacenavd_stand_in PRIVATE Threads::Threads)
