add_executable(teleop-vehicle main.cpp)
target_link_libraries(teleop-vehicle PRIVATE teleop::node)
target_compile_options(teleop-vehicle PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-vehicle RUNTIME DESTINATION bin COMPONENT vehicle)
