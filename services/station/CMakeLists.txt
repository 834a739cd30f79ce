add_executable(teleop-station main.cpp)
target_link_libraries(teleop-station PRIVATE teleop::node)
target_compile_options(teleop-station PRIVATE ${TELEOP_WARNINGS})
# Only the libraries this side's code calls: the station links no MuJoCo, the vehicle no
# libspnav (each registry is its own object, common/devices/registry.cpp, platform_registry.cpp).
target_link_options(teleop-station PRIVATE LINKER:--as-needed)
install(TARGETS teleop-station RUNTIME DESTINATION bin COMPONENT station)
