# What the station and vehicle executables share: CLI, common config sections, recording.
teleop_add_library(service SOURCES service_options.cpp session_log.cpp link_config.cpp foxglove_scene.cpp ready_file.cpp
  PUBLIC_DEPS teleop::config teleop::transport teleop::runtime teleop::log teleop::live teleop::link teleop::passivity teleop::safety teleop::math
              teleop::devices)  # devices: world_shape.hpp, the structure the scene draws
target_include_directories(teleop_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_service PRIVATE CLI11::CLI11)

if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(service_live_options_test SOURCES test/live_options_test.cpp LIBS teleop::service)
  teleop_add_gtest(service_options_test SOURCES test/service_options_test.cpp LIBS teleop::service)
  teleop_add_gtest(service_foxglove_scene_test SOURCES test/foxglove_scene_test.cpp LIBS teleop::service)
endif()
