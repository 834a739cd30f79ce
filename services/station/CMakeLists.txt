add_executable(teleop-station main.cpp)
target_link_libraries(teleop-station PRIVATE teleop::node)
target_compile_options(teleop-station PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-station RUNTIME DESTINATION bin COMPONENT station)
