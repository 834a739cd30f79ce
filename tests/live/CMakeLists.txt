# The live view end to end: live_feed (a 1 kHz producer recording through SessionLog with the
# Foxglove WebSocket server on) and Foxglove's own client and decoder from npm
# (tests/tools/live_client.mjs) in separate processes over a real loopback socket.
add_executable(live_feed live_feed.cpp)
target_link_libraries(live_feed PRIVATE teleop::service teleop::stats)
target_compile_options(live_feed PRIVATE ${TELEOP_WARNINGS})

find_package(nlohmann_json 3 REQUIRED)
find_program(TELEOP_NODE node)
# ~35 s on a loaded 2-core machine (the stalled-client case alone waits ~12 s for the kernel
# buffers to fill).
teleop_add_gtest(live_view_test SOURCES live_view_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(live_view_test PRIVATE TELEOP_NODE="${TELEOP_NODE}"
  TELEOP_LIVE_CLIENT="${PROJECT_SOURCE_DIR}/tests/tools/live_client.mjs"
  TELEOP_LIVE_FEED="$<TARGET_FILE:live_feed>" TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TELEOP_VEHICLE="$<TARGET_FILE:teleop-vehicle>" TELEOP_STATION="$<TARGET_FILE:teleop-station>")
add_dependencies(live_view_test live_feed teleop-vehicle teleop-station)
