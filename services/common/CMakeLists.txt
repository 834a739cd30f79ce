# What the station and vehicle executables share: CLI, common config sections, recording.
teleop_add_library(service SOURCES service_options.cpp session_log.cpp link_config.cpp
  PUBLIC_DEPS teleop::config teleop::transport teleop::runtime teleop::log teleop::live teleop::link teleop::passivity teleop::math)
target_include_directories(teleop_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
