teleop_add_library(stats INTERFACE)
