# Device interfaces (what real drivers implement) and their simulated implementations.
teleop_add_library(devices
  SOURCES simulated_haptic_device.cpp simulated_vehicle.cpp registry.cpp platform_registry.cpp
  PUBLIC_DEPS teleop::sim teleop::control teleop::math teleop::config)
