teleop_add_library(math INTERFACE PUBLIC_DEPS Eigen3::Eigen)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
