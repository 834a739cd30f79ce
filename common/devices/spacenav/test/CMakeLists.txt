teleop_add_gtest(spacenav_device_test
  SOURCES spacenav_device_test.cpp spacenavd_stand_in.cpp
  LIBS teleop::spacenav TIMEOUT 60)
