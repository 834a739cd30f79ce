teleop_add_library(control INTERFACE PUBLIC_DEPS teleop::math)
