find_package(nlohmann_json 3 REQUIRED)
teleop_add_gtest(live_protocol_test SOURCES protocol_test.cpp decimator_test.cpp
  LIBS teleop::live nlohmann_json::nlohmann_json)
teleop_add_gtest(live_server_test SOURCES live_server_test.cpp LIBS teleop::live)
