add_executable(teleop-station main.cpp station_config.cpp)
target_link_libraries(teleop-station PRIVATE teleop::service teleop::station teleop::devices teleop::safety)
target_compile_options(teleop-station PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-station RUNTIME DESTINATION bin COMPONENT station)
