teleop_add_library(msgs INTERFACE)
