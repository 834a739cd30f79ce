teleop_add_library(config
  SOURCES yaml_map.cpp
  PUBLIC_DEPS teleop::msgs
  PRIVATE_DEPS yaml-cpp)
