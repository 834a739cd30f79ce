# teleop-identify: offline identification of eq. (2) and (3) from recorded logs (tool.hpp).
# The logic is a small library so tests can run it in-process.
add_library(teleop_identify_tool STATIC log_series.cpp tool.cpp)
target_include_directories(teleop_identify_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_identify_tool PUBLIC teleop::identify teleop::log teleop::config teleop::stats
  PRIVATE teleop::control teleop::sim CLI11::CLI11)  # control, sim: the parameter lists --compare reads
target_compile_options(teleop_identify_tool PRIVATE ${TELEOP_WARNINGS})
# The figure script: from the source tree in a build tree, beside the binary once installed.
target_compile_definitions(teleop_identify_tool PRIVATE
  TELEOP_IDENTIFY_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_fit.py")

add_executable(teleop-identify main.cpp)
target_link_libraries(teleop-identify PRIVATE teleop_identify_tool teleop::runtime)  # process_signals.hpp
target_compile_options(teleop-identify PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-identify RUNTIME DESTINATION bin COMPONENT tools)
install(PROGRAMS plot_fit.py DESTINATION share/teleop COMPONENT tools)
