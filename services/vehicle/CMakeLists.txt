add_executable(teleop-vehicle main.cpp vehicle_config.cpp)
target_link_libraries(teleop-vehicle PRIVATE teleop::service teleop::vehicle teleop::devices teleop::safety)
target_compile_options(teleop-vehicle PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-vehicle RUNTIME DESTINATION bin COMPONENT vehicle)
