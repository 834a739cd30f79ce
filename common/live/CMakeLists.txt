# teleop_live: the live view, a Foxglove WebSocket server fed by the Recorder (live_server.hpp).
find_package(websocketpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

teleop_add_library(live
  SOURCES protocol.cpp live_server.cpp
  PUBLIC_DEPS teleop::log
  PRIVATE_DEPS websocketpp::websocketpp nlohmann_json::nlohmann_json Threads::Threads)

if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
