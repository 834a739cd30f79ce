teleop_add_library(math INTERFACE PUBLIC_DEPS Eigen3::Eigen)
