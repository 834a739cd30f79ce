add_executable(teleop-linkcheck main.cpp)
target_link_libraries(teleop-linkcheck PRIVATE teleop::transport teleop::stats teleop::config)
target_compile_options(teleop-linkcheck PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-linkcheck RUNTIME DESTINATION bin COMPONENT tools)
