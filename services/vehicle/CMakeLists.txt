add_executable(teleop-vehicle main.cpp)
target_link_libraries(teleop-vehicle PRIVATE teleop::node)
target_compile_options(teleop-vehicle PRIVATE ${TELEOP_WARNINGS})
# Only the libraries this side's code calls: the station links no MuJoCo, the vehicle no
# libspnav (each registry is its own object, common/devices/registry.cpp, platform_registry.cpp).
target_link_options(teleop-vehicle PRIVATE LINKER:--as-needed)
install(TARGETS teleop-vehicle RUNTIME DESTINATION bin COMPONENT vehicle)
