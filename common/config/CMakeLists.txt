teleop_add_library(config
  SOURCES yaml_map.cpp dds_config.cpp fields.cpp
  PUBLIC_DEPS teleop::msgs teleop::transport Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(config_test SOURCES test/yaml_map_test.cpp test/dds_config_test.cpp test/fields_test.cpp
                   LIBS teleop::config)
endif()
